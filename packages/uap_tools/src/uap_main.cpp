// The `uap` command line: one binary, sub-commands, `--help` on each.
// Exit status: 0 ok, 1 a failed evaluation or test, 2 bad input or usage (DESIGN §11).
#include "commands.hpp"

#include <CLI/CLI.hpp>

#include <iostream>
#include <string>

int main(int argc, char** argv) {
  using namespace uap::tools;
  CLI::App app{"uap: uncertainty-aware prediction and planning on CommonRoad scenarios"};
  app.require_subcommand(1);
  std::vector<Command> commands;
  add_scenario_commands(app, commands);
  add_sim_commands(app, commands);
  add_risk_commands(app, commands);
  add_dds_commands(app, commands);
  std::string command_line = "uap";
  for (int i = 1; i < argc; ++i) command_line += std::string(" ") + argv[i];
  add_prediction_commands(app, commands, command_line);

  // CLI11 takes an unknown first word for an extra argument and says only "A subcommand is required".
  if (argc > 1 && argv[1][0] != '-') {
    const std::string word = argv[1];
    std::string names;
    bool known = false;
    for (const auto& c : commands) {
      known = known || c.app->get_name() == word;
      names += (names.empty() ? "" : ", ") + c.app->get_name();
    }
    if (!known) {
      std::cerr << "uap: unknown sub-command '" << word << "'; the sub-commands are: " << names
                << " (uap --help; uap COMMAND --help)\n";
      return kBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kOk : kBadInput;
  }
  for (const auto& c : commands) {
    if (c.app->parsed()) return c.run();
  }
  return kBadInput;
}
