// uap_write_samples --out DIR: writes the shipped sample scenarios (scenarios/samples/).
#include "samples.hpp"

#include <CLI/CLI.hpp>

#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"uap_write_samples: write the hand-built sample scenarios as CommonRoad 2020a"};
  std::string out = "scenarios/samples";
  app.add_option("--out", out, "output folder (created if missing)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    for (const auto& p : uap::tools::write_sample_scenarios(out)) std::cout << "wrote " << p.string() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "uap_write_samples: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
