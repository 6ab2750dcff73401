// How a `uap` sub-command is declared: its arguments and the function that runs it, the options several
// sub-commands share (one name and help text each), and the rule that turns an exception into exit status 2.
#pragma once

#include "commands.hpp"

#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace uap::tools {

/// Runs a command's body; an exception it throws is reported as "uap NAME: what" on stderr and gives
/// kBadInput (DESIGN §11).
int run_command(const std::string& name, const std::function<int()>& body);

/// A sub-command being declared: its CLI11 node, on which to add options, and the arguments they fill.
template <class Args>
struct DeclaredCommand {
  CLI::App* app = nullptr;
  Args* args = nullptr;  ///< owned by the registered Command
};

/// Adds the sub-command NAME to `app` with fresh Args; `run(args)` is what runs when it was parsed.
template <class Args>
DeclaredCommand<Args> add_command(CLI::App& app, std::vector<Command>& out, const std::string& name,
                                  const std::string& description, int (*run)(const Args&)) {
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(name, description);
  out.push_back({sub, [args, run] { return run(*args); }});
  return {sub, args.get()};
}

/// FILE: the CommonRoad scenario of a one-scenario command (required).
void add_scenario_option(CLI::App& cmd, std::string& file);

/// --method: one method name from the methods file (required).
void add_method_option(CLI::App& cmd, std::string& method);

/// --planner: the planner type, for methods that take one.
void add_planner_option(CLI::App& cmd, std::string& planner);

/// --perception: a perception preset of uap_sim.
void add_perception_option(CLI::App& cmd, std::string& perception,
                           const std::string& help = "perception preset (default ideal)");

/// --methods: the methods file.
void add_methods_file_option(CLI::App& cmd, std::string& file);

/// Throws std::invalid_argument naming `planner` and the registered planner types unless it is one
/// of them ("" = each method's own: fine). Commands call it before they run anything.
void check_planner_type(const std::string& planner);

/// --jobs: how many worker processes (a whole number >= 1; anything else is a usage error).
void add_jobs_option(CLI::App& cmd, int& jobs, const std::string& help = "worker processes (default 1)");

}  // namespace uap::tools
