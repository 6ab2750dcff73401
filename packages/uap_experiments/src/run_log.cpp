// step_json / outcome_json: the JSON records of one closed-loop run.
#include "uap_experiments/run_log.hpp"

namespace uap::experiments {

nlohmann::json step_json(const sim::StepRecord& s) {
  nlohmann::json j = {{"step", s.step},
                      {"t_s", s.ego.t_s},
                      {"x", s.ego.x},
                      {"y", s.ego.y},
                      {"yaw", s.ego.yaw},
                      {"v", s.ego.v},
                      {"a", s.ego.a},
                      {"plan_ms", s.plan_ms},
                      {"status", std::string(core::to_string(s.status))},
                      {"reason", s.reason},
                      {"observed", s.observed},
                      {"present", s.present},
                      {"observed_ids", s.observed_ids}};
  j["risk_prediction"] = s.risk_prediction >= 0 ? nlohmann::json(s.risk_prediction) : nlohmann::json(nullptr);
  j["risk_ground_truth"] = s.risk_ground_truth >= 0 ? nlohmann::json(s.risk_ground_truth) : nlohmann::json(nullptr);
  return j;
}

nlohmann::json outcome_json(const std::string& file, const ScenarioResult& r) {
  return {{"file", file},
          {"scenario", r.scenario},
          {"method", r.method},
          {"planner", r.planner},
          {"perception", r.perception},
          {"outcome", r.outcome},
          {"planning_problem", r.planning_problem},
          {"failure_cause", r.failure_cause},
          {"goal_distance_m", r.goal_distance_m >= 0.0 ? nlohmann::json(r.goal_distance_m) : nlohmann::json(nullptr)},
          {"goal_failed", r.goal_failed},
          {"note", r.note},
          {"outcome_step", r.outcome_step},
          {"collision_obstacle", r.collision_obstacle >= 0 ? nlohmann::json(r.collision_obstacle) : nlohmann::json(nullptr)},
          {"time_to_goal_s", r.time_to_goal_s >= 0 ? nlohmann::json(r.time_to_goal_s) : nlohmann::json(nullptr)},
          {"mean_speed_mps", r.mean_speed_mps},
          {"steps", r.steps},
          {"plan_ms_mean", r.plan_ms_mean},
          {"plan_ms_max", r.plan_ms_max}};
}

}  // namespace uap::experiments
