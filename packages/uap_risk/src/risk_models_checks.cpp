// Algorithm 2's preliminary checks of the risk models: the mean trajectories of the check's
// components against the ego footprint (separating axes); a member fails when its weighted mode
// collision rate exceeds CC_th1, an obstacle when the share of failed members exceeds CC_th2.
#include "uap_risk/risk_models.hpp"

#include "risk_models_internal.hpp"
#include "uap_core/collision.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace uap::risk {

using core::PredictionSet;
using core::Trajectory;
using core::VehicleParameters;
using detail::CheckObstacle;
using detail::CheckPose;
using detail::ego_steps;
using detail::EgoStep;

namespace {

CheckDetail check_prepared(const UncertaintyRiskModel::Prepared& p, const RiskParameters& params,
                           const Trajectory& traj, const VehicleParameters& ego, std::vector<EgoStep>& steps) {
  CheckDetail out;
  ego_steps(traj, ego, p.t0, p.dt, p.max_steps, steps);
  const double r_ego = std::hypot(ego.length_m, ego.width_m) / 2.0;
  double worst_rate = 0.0;
  for (const CheckObstacle& co : p.checks) {
    CheckDetail::Obstacle ob;
    ob.obstacle_id = co.id;
    const int C = co.members * co.modes;
    ob.collides.assign(static_cast<std::size_t>(C), 0);
    const double reach = r_ego + co.radius;
    for (int c = 0; c < C; ++c) {
      for (int t = 0; t < co.steps; ++t) {
        const EgoStep& e = steps[static_cast<std::size_t>(t)];
        if (!e.valid) continue;
        const CheckPose& q = co.poses[static_cast<std::size_t>(c * co.steps + t)];
        const double dx = q.x - e.box.cx;
        const double dy = q.y - e.box.cy;
        if (dx * dx + dy * dy > reach * reach) continue;
        if (core::boxes_overlap(e.box, core::BoxFrame{q.x, q.y, q.c, q.s, co.half_length, co.half_width})) {
          ob.collides[static_cast<std::size_t>(c)] = 1;
          break;
        }
      }
    }
    ob.member_rate.assign(static_cast<std::size_t>(co.members), 0.0);
    int failed_members = 0;
    for (int m = 0; m < co.members; ++m) {
      double rate = 0.0;
      for (int k = 0; k < co.modes; ++k) {
        rate += co.weights[static_cast<std::size_t>(m * co.modes + k)] * ob.collides[static_cast<std::size_t>(m * co.modes + k)];
      }
      ob.member_rate[static_cast<std::size_t>(m)] = rate;
      if (rate > params.cc_th1) ++failed_members;
    }
    ob.rate = static_cast<double>(failed_members) / co.members;
    ob.pass = !(ob.rate > params.cc_th2);
    if (!ob.pass && out.result.pass) {
      out.result.pass = false;
      out.result.collision_rate = ob.rate;
      out.result.obstacle_id = co.id;
    }
    worst_rate = std::max(worst_rate, ob.rate);
    out.obstacles.push_back(std::move(ob));
  }
  if (out.result.pass) out.result.collision_rate = worst_rate;
  return out;
}

}  // namespace

CheckDetail UncertaintyRiskModel::check(const Trajectory& trajectory) const {
  std::lock_guard lock(mutex_);
  if (!prepared_) throw std::logic_error("UncertaintyRiskModel::check: prepare() was not called");
  workspace_->reserve(prepared_->max_steps, prepared_->max_components);
  return check_prepared(*prepared_, params_, trajectory, prepared_->ego, workspace_->ego);
}

core::PreliminaryCheckResult UncertaintyRiskModel::preliminary_check(const Trajectory& trajectory,
                                                                     const VehicleParameters& ego,
                                                                     const PredictionSet& predictions) const {
  std::unique_lock lock(mutex_);
  ensure_prepared(predictions, ego);
  workspace_->reserve(prepared_->max_steps, prepared_->max_components);
  return check_prepared(*prepared_, params_, trajectory, prepared_->ego, workspace_->ego).result;
}

}  // namespace uap::risk
