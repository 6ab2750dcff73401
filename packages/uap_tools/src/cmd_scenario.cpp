// `uap info` and `uap render`.
#include "commands.hpp"
#include "info.hpp"
#include "subcommand.hpp"
#include "uap_viz/scene_render.hpp"

#include "uap_scenario/io.hpp"

#include <algorithm>
#include <iostream>
#include <string>

namespace uap::tools {
namespace {

struct InfoArgs {
  std::vector<std::string> files;
  bool json = false;
};

int run_info(const InfoArgs& a) {
  std::vector<ScenarioSummary> rows;
  nlohmann::json out = nlohmann::json::array();
  int failed = 0;
  for (const auto& f : a.files) {
    try {
      rows.push_back(summarize(f));
      if (a.json) out.push_back(to_json(rows.back()));
    } catch (const std::exception& e) {
      std::cerr << "uap info: " << e.what() << "\n";
      ++failed;
    }
  }
  if (a.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    print_table(std::cout, rows);
    std::cout << rows.size() << " of " << a.files.size() << " files read\n";
  }
  return failed == 0 ? kOk : kBadInput;
}

struct RenderArgs {
  std::string file;
  std::string out;
  int step = 0;
};

/// The last time step the scenario says anything about: an obstacle's last state or occupancy, or a
/// goal's time interval end.
int last_step(const scenario::Scenario& sc) {
  int last = 0;
  for (const auto& o : sc.obstacles) last = std::max(last, o.last_step());
  for (const auto& pp : sc.planning_problems) {
    for (const auto& g : pp.goals) last = std::max(last, g.time_step.hi);
  }
  return last;
}

int run_render(const RenderArgs& a) {
  return run_command("render", [&] {
    const auto sc = scenario::read_scenario(a.file);
    // A step past the scenario's end would draw the road without a single obstacle, silently.
    if (const int last = last_step(sc); a.step < 0 || a.step > last) {
      throw std::invalid_argument("--step " + std::to_string(a.step) + ": " + a.file + " has time steps 0 to " +
                                  std::to_string(last) + " (its last obstacle state or goal time)");
    }
    viz::RenderOptions opt;
    opt.step = a.step;
    viz::render_scenario(sc, a.out, opt);
    std::cout << "wrote " << a.out << "\n";
    return kOk;
  });
}

}  // namespace

void add_scenario_commands(CLI::App& app, std::vector<Command>& out) {
  const auto [info, i] = add_command(app, out, "info", "scenario summary: counts, goal kinds, whether a route was found", run_info);
  info->add_option("FILE", i->files, "CommonRoad XML files (2017a, 2018a, 2018b, 2020a)")->required();
  info->add_flag("--json", i->json, "print a JSON array, one object per file (keys in docs/cli.md)");

  const auto [render, r] = add_command(app, out, "render", "draw a scenario: lanelets, obstacles at a step, ego start, goal",
                                       run_render);
  render->add_option("FILE", r->file, "CommonRoad XML file")->required();
  render->add_option("--out", r->out, "output picture, .png or .svg")->required();
  render->add_option("--step", r->step, "time step whose obstacle states are drawn, 0 to the scenario's last (default 0)");
}

}  // namespace uap::tools
