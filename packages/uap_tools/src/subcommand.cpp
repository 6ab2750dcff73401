// The options several `uap` sub-commands share, and the exception → exit status rule of a command.
#include "subcommand.hpp"

#include <exception>
#include <iostream>

namespace uap::tools {

int run_command(const std::string& name, const std::function<int()>& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    std::cerr << "uap " << name << ": " << e.what() << "\n";
    return kBadInput;
  }
}

void add_scenario_option(CLI::App& cmd, std::string& file) {
  cmd.add_option("FILE", file, "CommonRoad scenario")->required();
}

void add_method_option(CLI::App& cmd, std::string& method) {
  cmd.add_option("--method", method, "method name from scenarios/experiments/methods.yaml")->required();
}

void add_planner_option(CLI::App& cmd, std::string& planner) {
  cmd.add_option("--planner", planner, "planner type (sampling|refined), for methods that take one");
}

void add_perception_option(CLI::App& cmd, std::string& perception, const std::string& help) {
  cmd.add_option("--perception", perception, help);
}

void add_methods_file_option(CLI::App& cmd, std::string& file) {
  cmd.add_option("--methods", file, "methods file (default scenarios/experiments/methods.yaml)");
}

void add_jobs_option(CLI::App& cmd, int& jobs, const std::string& help) { cmd.add_option("--jobs", jobs, help); }

}  // namespace uap::tools
