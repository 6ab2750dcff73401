// Each command group registers its sub-commands on the `uap` app; main() runs the one parsed.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace uap::tools {

/// Exit status of the `uap` command (DESIGN §11).
enum ExitStatus : int { kOk = 0, kFailed = 1, kBadInput = 2 };

/// A registered sub-command: the CLI11 node and what to run when it was parsed.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

/// The human-readable outcome of one closed-loop run (`uap run`, `uap dds-run`), from the outcome JSON
/// (`experiments::outcome_json`): the outcome line, then "why: …" for a failure and "note: …" where the run has one.
std::string outcome_text(const nlohmann::json& outcome);

/// `info`, `render` (scenario commands).
void add_scenario_commands(CLI::App& app, std::vector<Command>& out);

/// `generate`, `run`, `evaluate`, `merge-results` (simulation commands, uap_sim).
void add_sim_commands(CLI::App& app, std::vector<Command>& out);

/// `risk` (every uap_risk model on one JSON case).
void add_risk_commands(CLI::App& app, std::vector<Command>& out);

/// `dds-run` (the closed loop as three processes over Fast DDS, uap_dds).
void add_dds_commands(CLI::App& app, std::vector<Command>& out);

/// `train`, `eval-prediction` (uap_prediction); `command_line` is recorded in trained models.
void add_prediction_commands(CLI::App& app, std::vector<Command>& out, const std::string& command_line);

}  // namespace uap::tools
