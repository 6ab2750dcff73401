// C_r of the risk models (max over steps of P * H per component, then g_ale and g_epi): the full
// path (evaluate_prepared: every step of every component, with detail()'s per-step traces) and the
// fast path (total_prepared: allocation-free, skipping the steps whose bound on P * H cannot raise a
// component's maximum). RiskModels.SkippingTotalEqualsTheFullBreakdown checks that they agree.
#include "uap_risk/risk_models.hpp"

#include "uap_risk/harm.hpp"

#include "collision_bound.hpp"
#include "plackett_kernel.hpp"
#include "risk_models_internal.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace uap::risk {

using core::PredictionSet;
using core::Trajectory;
using core::VehicleParameters;
using detail::aggregate;
using detail::BoundedStep;
using detail::ego_steps;
using detail::EgoStep;
using detail::PreparedGaussian;
using detail::PreparedObstacle;

namespace {

// total() drops a step whose bound on P * H is below this: far below the accuracy of P (~1e-13),
// and it spares integrating every step of a component that never comes near.
constexpr double kNegligibleRisk = 1e-15;

}  // namespace

core::RiskResult RiskDetail::to_result() const {
  core::RiskResult r;
  r.total = total;
  for (const auto& o : obstacles) r.per_obstacle.push_back({o.obstacle_id, o.risk, o.per_step, o.per_member, o.per_mode});
  return r;
}

namespace {

/// The collision state of ego step e with prepared Gaussian pg.
HeadingCollisionState harm_state(const PreparedObstacle& po, const PreparedGaussian& pg, const EgoStep& e,
                                 const VehicleParameters& ego) {
  HeadingCollisionState cs;
  cs.ego_x = e.box.cx;
  cs.ego_y = e.box.cy;
  cs.ego_cos = e.box.c;
  cs.ego_sin = e.box.s;
  cs.ego_v = e.v;
  cs.ego_mass_kg = ego.mass_kg;
  cs.obs_x = pg.g.mx;
  cs.obs_y = pg.g.my;
  cs.obs_cos = pg.harm_cos;
  cs.obs_sin = pg.harm_sin;
  cs.obs_v = pg.speed;
  cs.obs_mass_kg = po.mass;
  cs.obs_type = po.type;
  return cs;
}

/// H of the collision of ego step e with prepared Gaussian pg (the trigonometry-free form).
double harm_of(const PreparedObstacle& po, const PreparedGaussian& pg, const EgoStep& e, const VehicleParameters& ego,
               const HarmParameters& harm) {
  if (po.unit_harm) return 1.0;
  return collision_harm_combined(harm_state(po, pg, e, ego), harm);
}

/// The shared core of total() and detail(): C_r per component of every obstacle; with `detail`
/// also the per-step traces.
template <bool Detail>
double evaluate_prepared(const UncertaintyRiskModel::Prepared& p, const RiskModelSpec& spec,
                         const RiskParameters& params, const Trajectory& traj, const VehicleParameters& ego,
                         std::vector<EgoStep>& steps, std::vector<double>& acc, std::vector<double>& step_risk,
                         RiskDetail* out) {
  ego_steps(traj, ego, p.t0, p.dt, p.max_steps, steps);
  const double r_ego = std::hypot(ego.length_m, ego.width_m) / 2.0;
  const double floor = params.sigma_floor_m;
  double total = 0.0;
  for (const PreparedObstacle& po : p.obstacles) {
    const int C = po.components();
    std::fill(acc.begin(), acc.begin() + C, 0.0);
    const double reach = params.cutoff_m + r_ego + po.radius;
    const double reach2 = reach * reach;
    const double* w = p.weights.data() + po.weights;
    ObstacleDetail* od = nullptr;
    if constexpr (Detail) {
      out->obstacles.emplace_back();
      od = &out->obstacles.back();
      od->obstacle_id = po.id;
      od->members = po.members;
      od->modes = po.modes;
      od->components.resize(static_cast<std::size_t>(C));
      for (int c = 0; c < C; ++c) {
        ComponentTrace& ct = od->components[static_cast<std::size_t>(c)];
        ct.member = c / po.modes;
        ct.mode = c % po.modes;
        ct.weight = w[c];
        ct.p_collision.assign(static_cast<std::size_t>(po.steps), 0.0);
        ct.harm.assign(static_cast<std::size_t>(po.steps), 0.0);
        ct.risk.assign(static_cast<std::size_t>(po.steps), 0.0);
      }
      od->per_step.assign(static_cast<std::size_t>(po.steps), 0.0);
    }
    for (int t = 0; t < po.steps; ++t) {
      const EgoStep& e = steps[static_cast<std::size_t>(t)];
      if (!e.valid || !e.aabb.overlaps(p.step_boxes[po.boxes + static_cast<std::size_t>(t)])) continue;
      const PreparedGaussian* row = p.gaussians.data() + po.gaussians + static_cast<std::size_t>(t * C);
      bool any = false;
      for (int c = 0; c < C; ++c) {
        const PreparedGaussian& pg = row[c];
        if constexpr (Detail) step_risk[static_cast<std::size_t>(c)] = 0.0;
        if (!e.aabb.overlaps(pg.tail)) continue;
        const double dx = pg.g.mx - e.box.cx;
        const double dy = pg.g.my - e.box.cy;
        if (dx * dx + dy * dy > reach2) continue;
        const double pc = collision_probability(e.box, pg.g, floor, params.tail_sigma);
        if (!(pc > 0.0)) continue;
        const double h = harm_of(po, pg, e, ego, params.harm);
        const double r = pc * h;
        acc[static_cast<std::size_t>(c)] = std::max(acc[static_cast<std::size_t>(c)], r);
        if constexpr (Detail) {
          ComponentTrace& ct = od->components[static_cast<std::size_t>(c)];
          ct.p_collision[static_cast<std::size_t>(t)] = pc;
          ct.harm[static_cast<std::size_t>(t)] = h;
          ct.risk[static_cast<std::size_t>(t)] = r;
          step_risk[static_cast<std::size_t>(c)] = r;
          any = true;
        }
      }
      if constexpr (Detail) {
        if (any) {
          od->per_step[static_cast<std::size_t>(t)] =
              aggregate(step_risk.data(), w, po.members, po.modes, spec.aleatoric, spec.epistemic, nullptr);
        }
      }
    }
    double risk = 0.0;
    if constexpr (Detail) {
      od->per_member.assign(static_cast<std::size_t>(po.members), 0.0);
      risk = aggregate(acc.data(), w, po.members, po.modes, spec.aleatoric, spec.epistemic, od->per_member.data());
      od->per_mode.assign(static_cast<std::size_t>(po.modes), 0.0);
      for (int c = 0; c < C; ++c) {
        od->components[static_cast<std::size_t>(c)].max_risk = acc[static_cast<std::size_t>(c)];
        od->per_mode[static_cast<std::size_t>(c % po.modes)] += acc[static_cast<std::size_t>(c)] / po.members;
      }
      od->risk = risk;
    } else {
      risk = aggregate(acc.data(), w, po.members, po.modes, spec.aleatoric, spec.epistemic, nullptr);
    }
    total += risk;
  }
  if constexpr (Detail) out->total = total;
  return total;
}

/// total(): the same C_r as evaluate_prepared, with skipping. A component's C_r is max_t P_t H_t;
/// per component the steps that pass the tail-box and cut-off tests get H_t and the cheap bound
/// B_t >= P_t (collision_probability_bound's, batched over the step's components) and are visited
/// in decreasing B_t H_t; P_t is integrated until B_t H_t <= the running maximum. Every skipped
/// step has P_t H_t <= B_t H_t <= maximum (the bound's margin covers rounding), so the result
/// equals the unskipped one up to the accuracy of P (~1e-13) and the kNegligibleRisk floor.
double total_prepared(const UncertaintyRiskModel::Prepared& p, const RiskModelSpec& spec, const RiskParameters& params,
                      const Trajectory& traj, UncertaintyRiskModel::Workspace& ws) {
  const VehicleParameters& ego = p.ego;
  ego_steps(traj, ego, p.t0, p.dt, p.max_steps, ws.ego);
  const double r_ego = std::hypot(ego.length_m, ego.width_m) / 2.0;
  const double floor = params.sigma_floor_m;
  const double tail = params.tail_sigma;
  const std::size_t stride = static_cast<std::size_t>(ws.pending_stride);
  double total = 0.0;
  for (const PreparedObstacle& po : p.obstacles) {
    const int C = po.components();
    const double reach = params.cutoff_m + r_ego + po.radius;
    const double reach2 = reach * reach;
    std::fill(ws.pending_count.begin(), ws.pending_count.begin() + C, 0);
    bool any = false;
    for (int t = 0; t < po.steps; ++t) {
      const EgoStep& e = ws.ego[static_cast<std::size_t>(t)];
      if (!e.valid || !e.aabb.overlaps(p.step_boxes[po.boxes + static_cast<std::size_t>(t)])) continue;
      const PreparedGaussian* row = p.gaussians.data() + po.gaussians + static_cast<std::size_t>(t * C);
      // The bounds of every component of this step: distances first, then one batched Phi.
      int live = 0;
      int args = 0;
      for (int c = 0; c < C; ++c) {
        const PreparedGaussian& pg = row[c];
        if (!e.aabb.overlaps(pg.tail)) continue;
        const double dx = pg.g.mx - e.box.cx;
        const double dy = pg.g.my - e.box.cy;
        if (dx * dx + dy * dy > reach2) continue;
        if (detail::bound_arguments(e.box, pg.g, floor, tail, ws.bound_z.data() + args) == 0) continue;
        ws.bound_comp[static_cast<std::size_t>(live)] = c;
        ++live;
        args += 3;
      }
      if (live == 0) continue;
      detail::tail_mass_batch(ws.bound_z.data(), args, ws.bound_phi.data());
      // The harms of the live components, their exponentials batched as well.
      if (!po.unit_harm) {
        for (int l = 0; l < live; ++l) {
          const PreparedGaussian& pg = row[ws.bound_comp[static_cast<std::size_t>(l)]];
          collision_harm_logits(harm_state(po, pg, e, ego), params.harm, ws.harm_x.data() + 2 * static_cast<std::size_t>(l));
        }
        detail::logistic_batch(ws.harm_x.data(), 2 * live, ws.harm_p.data());
      }
      const double* phi = ws.bound_phi.data();
      for (int l = 0; l < live; ++l) {
        const int c = ws.bound_comp[static_cast<std::size_t>(l)];
        const double bp = detail::bound_from_masses(phi[0] + phi[1] + phi[2]);
        phi += 3;
        const double h = po.unit_harm ? 1.0
                                      : combine_harm(ws.harm_p[2 * static_cast<std::size_t>(l)],
                                                     ws.harm_p[2 * static_cast<std::size_t>(l) + 1],
                                                     params.harm.combination);
        const double b = bp * h;
        if (!(b > kNegligibleRisk)) continue;
        int& count = ws.pending_count[static_cast<std::size_t>(c)];
        // Insertion into the component's list, kept sorted by decreasing bound.
        BoundedStep* list = ws.pending.data() + static_cast<std::size_t>(c) * stride;
        int i = count++;
        while (i > 0 && list[i - 1].bound < b) {
          list[i] = list[i - 1];
          --i;
        }
        list[i] = {b, h, t};
        any = true;
      }
    }
    if (!any) continue;  // every component risk is 0
    for (int c = 0; c < C; ++c) {
      const BoundedStep* list = ws.pending.data() + static_cast<std::size_t>(c) * stride;
      const int n = ws.pending_count[static_cast<std::size_t>(c)];
      double best = 0.0;
      for (int i = 0; i < n; ++i) {
        if (list[i].bound <= best) break;
        const int t = list[i].step;
        const double h = list[i].harm;
        const EgoStep& e = ws.ego[static_cast<std::size_t>(t)];
        const PreparedGaussian& pg = p.gaussians[po.gaussians + static_cast<std::size_t>(t * C + c)];
        const double pc = collision_probability(e.box, pg.g, floor, tail);
        if (!(pc > 0.0)) continue;
        best = std::max(best, pc * h);
      }
      ws.acc[static_cast<std::size_t>(c)] = best;
    }
    total += aggregate(ws.acc.data(), p.weights.data() + po.weights, po.members, po.modes, spec.aleatoric,
                       spec.epistemic, nullptr);
  }
  return total;
}

}  // namespace

double UncertaintyRiskModel::total(const Trajectory& trajectory, Workspace& workspace) const {
  const Prepared* p = prepared_.get();
  if (!p) throw std::logic_error("UncertaintyRiskModel::total: prepare() was not called");
  workspace.reserve(p->max_steps, p->max_components);
  return total_prepared(*p, spec_, params_, trajectory, workspace);
}

double UncertaintyRiskModel::total(const Trajectory& trajectory) const {
  std::lock_guard lock(mutex_);
  return total(trajectory, *workspace_);
}

RiskDetail UncertaintyRiskModel::detail(const Trajectory& trajectory) const {
  std::lock_guard lock(mutex_);
  if (!prepared_) throw std::logic_error("UncertaintyRiskModel::detail: prepare() was not called");
  workspace_->reserve(prepared_->max_steps, prepared_->max_components);
  RiskDetail d;
  evaluate_prepared<true>(*prepared_, spec_, params_, trajectory, prepared_->ego, workspace_->ego, workspace_->acc,
                          workspace_->step_risk, &d);
  return d;
}

core::RiskResult UncertaintyRiskModel::evaluate(const Trajectory& trajectory, const VehicleParameters& ego,
                                                const PredictionSet& predictions) const {
  std::unique_lock lock(mutex_);
  ensure_prepared(predictions, ego);
  workspace_->reserve(prepared_->max_steps, prepared_->max_components);
  RiskDetail d;
  evaluate_prepared<true>(*prepared_, spec_, params_, trajectory, prepared_->ego, workspace_->ego, workspace_->acc,
                          workspace_->step_risk, &d);
  return d.to_result();
}

}  // namespace uap::risk
