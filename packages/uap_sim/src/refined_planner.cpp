// The refined planner: sampling, Ipopt refinement, re-scoring, the better of the two.
#include "uap_sim/refined_planner.hpp"

#include "uap_core/collision.hpp"

#include <chrono>
#include <cmath>
#include <limits>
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

double prediction_clearance(const core::Trajectory& trajectory, const core::PredictionSet& predictions,
                            double ego_length_m) {
  double out = std::numeric_limits<double>::infinity();
  if (!(predictions.dt_s > 0.0)) return out;
  const auto& st = trajectory.states;
  for (const core::ObstaclePrediction& o : predictions.obstacles) {
    const double reach = 0.5 * (ego_length_m + o.length_m());
    for (std::size_t k = 1; k < st.size(); ++k) {
      // prediction step t is at t0 + (t + 1) dt
      const int t = static_cast<int>(std::lround((st[k].t_s - predictions.t0_s) / predictions.dt_s)) - 1;
      if (t < 0 || t >= o.steps()) continue;
      for (int m = 0; m < o.members(); ++m) {
        for (int j = 0; j < o.modes(); ++j) {
          const core::Vec2& mu = o.at(m, j, t).mean;
          out = std::min(out, std::hypot(mu.x() - st[k].x, mu.y() - st[k].y) - reach);
        }
      }
    }
  }
  return out;
}

bool overlaps_prediction(const core::Trajectory& trajectory, const core::PredictionSet& predictions, double ego_length_m,
                         double ego_width_m, double margin_m) {
  const auto& st = trajectory.states;
  if (!(predictions.dt_s > 0.0) || st.empty()) return false;
  for (const core::ObstaclePrediction& o : predictions.obstacles) {
    for (int m = 0; m < o.members(); ++m) {
      for (int j = 0; j < o.modes(); ++j) {
        for (int t = 0; t < o.steps(); ++t) {
          const core::Vec2& mu = o.at(m, j, t).mean;
          // prediction step t is at t0 + (t + 1) dt
          const double t_s = predictions.t0_s + (t + 1) * predictions.dt_s;
          const auto k = static_cast<std::size_t>(std::lround((t_s - st.front().t_s) / predictions.dt_s));
          if (k < 1 || k >= st.size() || std::abs(st[k].t_s - t_s) > 1e-6) continue;
          const core::BoxFrame ego = core::BoxFrame::of(core::footprint(st[k], ego_length_m, ego_width_m), margin_m);
          const core::BoxFrame obstacle = core::BoxFrame::of(core::OrientedBox{mu, o.heading(m, j, t), o.length_m(), o.width_m()});
          if (core::boxes_overlap(ego, obstacle)) return true;
        }
      }
    }
  }
  return false;
}

RefinedPlanner::RefinedPlanner(planning::SamplingPlannerConfig sampling, refiner::RefinerConfig refiner)
    : sampling_(std::move(sampling)), refiner_(std::move(refiner)) {}

core::Trajectory RefinedPlanner::continuation(const core::State& ego, int steps) const {
  core::Trajectory out;
  const auto& st = last_refined_.states;
  const double dt = last_refined_.dt_s;
  if (st.size() < 2 || !(dt > 0.0)) return out;
  std::size_t k = 0;
  while (k < st.size() && st[k].t_s < ego.t_s - 1e-6) ++k;
  if (k >= st.size() || std::abs(st[k].t_s - ego.t_s) > 1e-6) return out;
  out.dt_s = dt;
  out.states.assign(st.begin() + static_cast<std::ptrdiff_t>(k), st.end());
  out.states.front() = ego;
  while (static_cast<int>(out.states.size()) < steps + 1) {
    core::State s = out.states.back();
    s.x += s.v * dt * std::cos(s.yaw);
    s.y += s.v * dt * std::sin(s.yaw);
    s.t_s += dt;
    s.a = 0.0;
    s.curvature = 0.0;
    out.states.push_back(s);
  }
  return out;
}

core::PlanResult RefinedPlanner::plan(const core::PlanningContext& ctx) {
  const auto t0 = std::chrono::steady_clock::now();
  core::PlanResult result = sampling_.plan(ctx);
  const core::Trajectory previous = std::exchange(last_refined_, core::Trajectory{});
  if (result.status != core::PlanStatus::ok && !previous.states.empty()) {
    last_refined_ = previous;
    core::Trajectory rest = continuation(ctx.ego, sampling_.config().horizon_steps());
    last_refined_ = {};
    if (!rest.states.empty() && sampling_.score(ctx, rest).rejection == planning::Rejection::none) {
      result.trajectory = rest;
      result.status = core::PlanStatus::ok;
      result.reason = "previous_refined";
      last_refined_ = std::move(rest);
      return result;
    }
  }
  if (result.status != core::PlanStatus::ok || result.trajectory.states.size() < 2) return result;
  const planning::SamplingPlanDetails& details = sampling_.last_details();
  // The NLP has no goal terms: while the goal's window closes within the horizon, the lattice's
  // selection (which C_goal made) is executed as it is.
  if (details.target.has_goal && details.target.t_hi_s - ctx.ego.t_s <= sampling_.config().sampling.horizon_s) {
    result.status = core::PlanStatus::fallback;
    result.reason = "goal_window_within_horizon";
    return result;
  }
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
  // Never less safe than the sampled selection: comfort may not buy risk (the NLP weighs its own
  // risk term against comfort; the method's model decides here).
  if (sampled.rejection == planning::Rejection::none && mine.cost.risk > sampled.cost.risk) {
    return finish(core::PlanStatus::fallback, "riskier_than_sampled");
  }
  // ... nor may it bring the ego closer to a predicted obstacle than the sampled plan does, once
  // that gap is under kRefinedClearance_m (a tiny covariance makes both risks ~0 at any gap).
  if (sampled.rejection == planning::Rejection::none && ctx.predictions != nullptr) {
    const double gap_sampled = prediction_clearance(result.trajectory, *ctx.predictions, ctx.vehicle.length_m);
    const double gap_refined = prediction_clearance(refined.trajectory, *ctx.predictions, ctx.vehicle.length_m);
    if (gap_refined < std::min(gap_sampled, kRefinedClearance_m)) {
      return finish(core::PlanStatus::fallback, "closer_than_sampled");
    }
    // ... nor touch a predicted obstacle's box where the sampled plan does not (the preliminary
    // check passes small overlap rates, and both clearances can be negative side by side).
    const double len = ctx.vehicle.length_m, wid = ctx.vehicle.width_m;
    if (overlaps_prediction(refined.trajectory, *ctx.predictions, len, wid, kRefinedOverlapMargin_m) &&
        !overlaps_prediction(result.trajectory, *ctx.predictions, len, wid, kRefinedOverlapMargin_m)) {
      return finish(core::PlanStatus::fallback, "overlaps_prediction");
    }
  }
  const double L = ctx.vehicle.wheelbase_m();
  const refiner::ComparisonConfig& cmp = refiner_.config().comparison;
  const double refined_total = mine.cost.total + comfort_cost(refined.trajectory, ctx.ego, L, cmp);
  if (sampled.rejection == planning::Rejection::none &&
      refined_total > sampled.cost.total + comfort_cost(result.trajectory, ctx.ego, L, cmp)) {
    return finish(core::PlanStatus::fallback, "worse_than_sampled");
  }
  result.trajectory = refined.trajectory;
  last_refined_ = refined.trajectory;
  return finish(core::PlanStatus::ok, "");
}

}  // namespace uap::sim
