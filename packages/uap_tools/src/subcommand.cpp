// The options several `uap` sub-commands share, and the exception → exit status rule of a command.
#include "subcommand.hpp"

#include "uap_sim/methods.hpp"

#include <algorithm>
#include <charconv>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <system_error>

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

void add_jobs_option(CLI::App& cmd, int& jobs, const std::string& help) {
  // 0 or a negative count used to run with one worker without a word.
  const CLI::Validator at_least_one(
      [](std::string& v) {
        int n = 0;
        const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), n);
        if (ec == std::errc() && end == v.data() + v.size() && n >= 1) return std::string();
        return "must be a whole number >= 1 (worker processes), got '" + v + "'";
      },
      "N >= 1");
  cmd.add_option("--jobs", jobs, help)->check(at_least_one);
}

void check_planner_type(const std::string& planner) {
  if (planner.empty()) return;
  const std::vector<std::string> types = sim::planner_types();
  if (std::find(types.begin(), types.end(), planner) != types.end()) return;
  std::string have;
  for (const auto& t : types) have += (have.empty() ? "" : ", ") + t;
  throw std::invalid_argument("--planner '" + planner + "': no such planner type (have: " + have + ")");
}

}  // namespace uap::tools
