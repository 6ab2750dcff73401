// `uap info` and `uap render`.
#include "commands.hpp"
#include "info.hpp"
#include "uap_viz/scene_render.hpp"

#include "uap_scenario/io.hpp"

#include <iostream>
#include <memory>
#include <string>

namespace uap::tools {
namespace {

int run_info(const std::vector<std::string>& files, bool json) {
  std::vector<ScenarioSummary> rows;
  nlohmann::json out = nlohmann::json::array();
  int failed = 0;
  for (const auto& f : files) {
    try {
      rows.push_back(summarize(f));
      if (json) out.push_back(to_json(rows.back()));
    } catch (const std::exception& e) {
      std::cerr << "uap info: " << e.what() << "\n";
      ++failed;
    }
  }
  if (json) {
    std::cout << out.dump(2) << "\n";
  } else {
    print_table(std::cout, rows);
    std::cout << rows.size() << " of " << files.size() << " files read\n";
  }
  return failed == 0 ? kOk : kBadInput;
}

int run_render(const std::string& file, const std::string& out, int step) {
  try {
    const auto sc = scenario::read_scenario(file);
    viz::RenderOptions opt;
    opt.step = step;
    viz::render_scenario(sc, out, opt);
    std::cout << "wrote " << out << "\n";
    return kOk;
  } catch (const std::exception& e) {
    std::cerr << "uap render: " << e.what() << "\n";
    return kBadInput;
  }
}

}  // namespace

void add_scenario_commands(CLI::App& app, std::vector<Command>& out) {
  struct InfoArgs {
    std::vector<std::string> files;
    bool json = false;
  };
  auto info_args = std::make_shared<InfoArgs>();
  auto* info = app.add_subcommand("info", "scenario summary: counts, goal kinds, whether a route was found");
  info->add_option("FILE", info_args->files, "CommonRoad XML files (2017a, 2018a, 2018b, 2020a)")->required();
  info->add_flag("--json", info_args->json, "print a JSON array, one object per file (keys in docs/cli.md)");
  out.push_back({info, [info_args] { return run_info(info_args->files, info_args->json); }});

  struct RenderArgs {
    std::string file;
    std::string out;
    int step = 0;
  };
  auto render_args = std::make_shared<RenderArgs>();
  auto* render = app.add_subcommand("render", "draw a scenario: lanelets, obstacles at a step, ego start, goal");
  render->add_option("FILE", render_args->file, "CommonRoad XML file")->required();
  render->add_option("--out", render_args->out, "output picture, .png or .svg")->required();
  render->add_option("--step", render_args->step, "time step whose obstacle states are drawn (default 0)");
  out.push_back({render, [render_args] { return run_render(render_args->file, render_args->out, render_args->step); }});
}

}  // namespace uap::tools
