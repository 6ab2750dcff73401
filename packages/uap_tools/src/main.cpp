// The `uap` command line: one binary, sub-commands, `--help` on each.
// Exit status: 0 ok, 1 a failed evaluation or test, 2 bad input or usage (DESIGN §11).
#include "info.hpp"
#include "render.hpp"

#include "uap_scenario/io.hpp"

#include <CLI/CLI.hpp>

#include <iostream>
#include <string>
#include <vector>

namespace {

constexpr int kBadInput = 2;

int run_info(const std::vector<std::string>& files, bool json) {
  std::vector<uap::tools::ScenarioSummary> rows;
  nlohmann::json out = nlohmann::json::array();
  int failed = 0;
  for (const auto& f : files) {
    try {
      rows.push_back(uap::tools::summarize(f));
      if (json) out.push_back(uap::tools::to_json(rows.back()));
    } catch (const std::exception& e) {
      std::cerr << "uap info: " << e.what() << "\n";
      ++failed;
    }
  }
  if (json) {
    std::cout << out.dump(2) << "\n";
  } else {
    uap::tools::print_table(std::cout, rows);
    std::cout << rows.size() << " of " << files.size() << " files read\n";
  }
  return failed == 0 ? 0 : kBadInput;
}

int run_render(const std::string& file, const std::string& out, int step) {
  try {
    const auto sc = uap::scenario::read_scenario(file);
    uap::tools::RenderOptions opt;
    opt.step = step;
    uap::tools::render_scenario(sc, out, opt);
    std::cout << "wrote " << out << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "uap render: " << e.what() << "\n";
    return kBadInput;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"uap: uncertainty-aware prediction and planning on CommonRoad scenarios"};
  app.require_subcommand(1);

  std::vector<std::string> info_files;
  bool info_json = false;
  auto* info = app.add_subcommand("info", "scenario summary: counts, goal kinds, whether a route was found");
  info->add_option("FILE", info_files, "CommonRoad XML files (2017a, 2018a, 2018b, 2020a)")->required();
  info->add_flag("--json", info_json, "print a JSON array, one object per file (keys in docs/cli.md)");

  std::string render_file;
  std::string render_out;
  int render_step = 0;
  auto* render = app.add_subcommand("render", "draw a scenario: lanelets, obstacles at a step, ego start, goal");
  render->add_option("FILE", render_file, "CommonRoad XML file")->required();
  render->add_option("--out", render_out, "output picture, .png or .svg")->required();
  render->add_option("--step", render_step, "time step whose obstacle states are drawn (default 0)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kBadInput;
  }

  if (info->parsed()) return run_info(info_files, info_json);
  if (render->parsed()) return run_render(render_file, render_out, render_step);
  return kBadInput;
}
