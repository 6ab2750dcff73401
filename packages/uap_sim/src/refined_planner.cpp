// The refined planner: sampling, Ipopt refinement, re-scoring, the better of the two.
#include "uap_sim/refined_planner.hpp"

#include <chrono>
#include <cmath>
#include <utility>

namespace uap::sim {

double comfort_cost(const core::Trajectory& trajectory, const core::State& ego, double wheelbase_m,
                    const refiner::ComparisonConfig& weights) {
  const auto& st = trajectory.states;
  if (st.size() < 2) return 0.0;
  const double dt = trajectory.dt_s > 0.0 ? trajectory.dt_s : 0.1;
  double jerk = 0.0, steer = 0.0;
  double a_prev = ego.a;
  double delta_prev = std::atan(wheelbase_m * ego.curvature);
  for (std::size_t k = 1; k < st.size(); ++k) {
    const double a = (st[k].v - st[k - 1].v) / dt;  // as the evaluation measures the driven speeds
    const double delta = std::atan(wheelbase_m * st[k].curvature);
    jerk += std::abs(a - a_prev) / dt;
    steer += std::abs(delta - delta_prev) / dt;
    a_prev = a, delta_prev = delta;
  }
  const auto n = static_cast<double>(st.size() - 1);
  return weights.k_jerk * jerk / n + weights.k_steering_rate * steer / n;
}

RefinedPlanner::RefinedPlanner(planning::SamplingPlannerConfig sampling, refiner::RefinerConfig refiner)
    : sampling_(std::move(sampling)), refiner_(std::move(refiner)) {}

core::PlanResult RefinedPlanner::plan(const core::PlanningContext& ctx) {
  const auto t0 = std::chrono::steady_clock::now();
  core::PlanResult result = sampling_.plan(ctx);
  if (result.status != core::PlanStatus::ok || result.trajectory.states.size() < 2) return result;
  const planning::SamplingPlanDetails& details = sampling_.last_details();
  const refiner::RefineResult refined =
      refiner_.refine(ctx, result.trajectory, details.desired_speed_mps, nullptr,
                      [this](double s) { return sampling_.lateral_target_m(s); });
  result.timings.refine_ms = refined.solve_ms;
  const auto finish = [&](core::PlanStatus status, std::string reason) {
    result.status = status;
    result.reason = std::move(reason);
    result.timings.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return result;
  };
  if (!refined.accepted) return finish(core::PlanStatus::fallback, refined.reason);
  const planning::SamplingPlanner::Score mine = sampling_.score(ctx, refined.trajectory);
  if (mine.rejection != planning::Rejection::none) {
    return finish(core::PlanStatus::fallback, "infeasible_after_check/" + std::string(planning::to_string(mine.rejection)));
  }
  // The sampled selection's cost under the same terms (candidates may not be kept in the result),
  // both with the comfort the NLP traded eq. 4 against.
  const planning::SamplingPlanner::Score sampled = sampling_.score(ctx, result.trajectory);
  const double L = ctx.vehicle.wheelbase_m();
  const refiner::ComparisonConfig& cmp = refiner_.config().comparison;
  const double refined_total = mine.cost.total + comfort_cost(refined.trajectory, ctx.ego, L, cmp);
  if (sampled.rejection == planning::Rejection::none &&
      refined_total > sampled.cost.total + comfort_cost(result.trajectory, ctx.ego, L, cmp)) {
    return finish(core::PlanStatus::fallback, "worse_than_sampled");
  }
  result.trajectory = refined.trajectory;
  return finish(core::PlanStatus::ok, "");
}

}  // namespace uap::sim
