// The JSON records of one closed-loop run, shared by `uap run --json`, its steps.jsonl and
// `uap dds-run --json`: one object per executed step and the outcome object (keys in docs/cli.md).
#pragma once

#include "uap_experiments/metrics.hpp"
#include "uap_sim/simulator.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace uap::experiments {

/// step, t_s, x, y, yaw, v, a, plan_ms, status, observed, present, observed_ids, risk_prediction,
/// risk_ground_truth (null when not computed).
[[nodiscard]] nlohmann::json step_json(const sim::StepRecord& step);

/// file, scenario, method, planner, perception, outcome, outcome_step, collision_obstacle,
/// time_to_goal_s (null when none), mean_speed_mps, steps, plan_ms_mean, plan_ms_max.
[[nodiscard]] nlohmann::json outcome_json(const std::string& file, const ScenarioResult& result);

}  // namespace uap::experiments
