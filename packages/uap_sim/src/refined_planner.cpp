// The refined planner: sampling, Ipopt refinement, re-scoring, the better of the two.
#include "uap_sim/refined_planner.hpp"

#include <chrono>
#include <utility>

namespace uap::sim {

RefinedPlanner::RefinedPlanner(planning::SamplingPlannerConfig sampling, refiner::RefinerConfig refiner)
    : sampling_(std::move(sampling)), refiner_(std::move(refiner)) {}

core::PlanResult RefinedPlanner::plan(const core::PlanningContext& ctx) {
  const auto t0 = std::chrono::steady_clock::now();
  core::PlanResult result = sampling_.plan(ctx);
  if (result.status != core::PlanStatus::ok || result.trajectory.states.size() < 2) return result;
  const planning::SamplingPlanDetails& details = sampling_.last_details();
  const refiner::RefineResult refined = refiner_.refine(ctx, result.trajectory, details.desired_speed_mps);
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
  // The sampled selection's cost under the same terms (candidates may not be kept in the result).
  const planning::SamplingPlanner::Score sampled = sampling_.score(ctx, result.trajectory);
  if (sampled.rejection == planning::Rejection::none && mine.cost.total > sampled.cost.total) {
    return finish(core::PlanStatus::fallback, "worse_than_sampled");
  }
  result.trajectory = refined.trajectory;
  return finish(core::PlanStatus::ok, "");
}

}  // namespace uap::sim
