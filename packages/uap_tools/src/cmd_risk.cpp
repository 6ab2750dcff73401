// `uap risk [--json] FILE|-`: every risk model of uap_risk on one JSON case (schema in
// packages/uap_risk/README.md), as JSON or as a readable table.
#include "commands.hpp"
#include "subcommand.hpp"

#include "uap_risk/risk_case.hpp"
#include "uap_risk/risk_models.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace uap::tools {
namespace {

/// A risk case is one planning cycle's numbers: a few hundred kB at most.
constexpr std::uintmax_t kMaxCaseBytes = std::uintmax_t{64} << 20;

struct RiskArgs {
  std::string file;
  bool json = false;
};

/// The case text of FILE, or of stdin for "-".
std::string read_case_text(const std::string& file) {
  if (file == "-") {
    std::ostringstream ss;
    ss << std::cin.rdbuf();
    return ss.str();
  }
  std::error_code ec;
  // A folder opens as an empty stream: the JSON parser would say only "unexpected end of input".
  if (std::filesystem::is_directory(file, ec)) throw std::runtime_error("is a folder, not a JSON risk case");
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot open the file");
  if (const auto size = std::filesystem::file_size(file, ec); !ec && size > kMaxCaseBytes) {
    throw std::runtime_error("the file has " + std::to_string(size >> 20) + " MiB, more than the " +
                             std::to_string(kMaxCaseBytes >> 20) + " MiB a risk case may have");
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string number_text(const nlohmann::json& v) {
  if (v.is_null()) return "-";
  std::ostringstream ss;
  ss << std::setprecision(6) << v.get<double>();
  return ss.str();
}

std::string check_text(const nlohmann::json& c) {
  std::ostringstream ss;
  ss << c.at("variant").get<std::string>() << " " << (c.at("pass").get<bool>() ? "pass" : "FAIL") << " (rate "
     << std::setprecision(3) << c.at("collision_rate").get<double>();
  if (!c.at("pass").get<bool>()) ss << ", obstacle " << c.at("obstacle_id").get<int>();
  ss << ")";
  return ss.str();
}

/// One row per model: total, each obstacle's contribution, its preliminary check; then the checks.
void print_table(std::ostream& os, const nlohmann::json& report) {
  const auto& models = report.at("models");
  const auto& obstacles = report.at("obstacles");
  os << std::left << std::setw(24) << "model" << std::setw(14) << "total";
  for (const auto& o : obstacles) {
    const std::string head = "obstacle " + std::to_string(o.at("id").get<int>());
    os << std::setw(14) << head;
  }
  os << "check\n";
  for (const std::string& name : risk::risk_model_names()) {
    if (!models.contains(name)) {  // ground_truth without obstacle states for every step
      os << std::setw(24) << name << "- (needs the obstacles' states for every prediction step)\n";
      continue;
    }
    const auto& m = models.at(name);
    os << std::setw(24) << name << std::setw(14) << number_text(m.at("total"));
    for (const auto& o : m.at("per_obstacle")) os << std::setw(14) << number_text(o.at("risk"));
    os << check_text(m.at("check")) << "\n";
  }
  os << "\npreliminary checks:";
  for (const auto& [variant, c] : report.at("checks").items()) os << "  " << check_text(c);
  os << "\n";
}

int run_risk(const RiskArgs& a) {
  const std::string name = a.file == "-" ? std::string("<stdin>") : a.file;
  nlohmann::json report;
  try {
    const std::string text = read_case_text(a.file);
    if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
      throw std::invalid_argument("the file is empty: a risk case is a JSON object (packages/uap_risk/README.md)");
    }
    nlohmann::json input;
    try {
      input = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for 1e999
      throw std::invalid_argument(std::string("not valid JSON: ") + e.what());
    }
    report = risk::evaluate_case(input);
  } catch (const std::exception& e) {
    std::cerr << "uap risk: " << name << ": " << e.what() << "\n";
    return kBadInput;
  }
  if (a.json) {
    // The summary first (nlohmann::json keeps keys sorted; the report's order is for reading).
    nlohmann::ordered_json ordered;
    for (const char* key : {"totals", "parameters", "checks", "models", "obstacles", "ego"}) {
      ordered[key] = nlohmann::ordered_json::parse(report.at(key).dump());
    }
    std::cout << ordered.dump(2) << "\n";
  } else {
    print_table(std::cout, report);
  }
  return kOk;
}

}  // namespace

void add_risk_commands(CLI::App& app, std::vector<Command>& out) {
  const auto [risk, args] = add_command(
      app, out, "risk",
      "every risk model and preliminary check on one JSON case (ego, obstacles, PredictionSet; schema in packages/uap_risk/README.md)",
      run_risk);
  risk->add_option("FILE", args->file, "the case as JSON, or - for stdin")->required();
  risk->add_flag("--json", args->json, "print every model's numbers as JSON (keys in docs/cli.md) instead of a table");
}

}  // namespace uap::tools
