// SamplingPlanner::plan: Algorithm 2 of the paper for one cycle.
#include "uap_sampling_planner/sampling_planner.hpp"

#include "uap_sampling_planner/cost.hpp"
#include "uap_sampling_planner/road_boundary.hpp"

#include "uap_core/occupancy.hpp"
#include "uap_core/reference_path.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace uap::planning {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

constexpr double kInf = std::numeric_limits<double>::infinity();


core::CandidateTier tier_of(Rejection r) {
  switch (r) {
    case Rejection::none: return core::CandidateTier::valid;
    case Rejection::collision_check: return core::CandidateTier::collision_check_failed;
    case Rejection::off_road: return core::CandidateTier::off_road;
    default: return core::CandidateTier::infeasible;
  }
}

}  // namespace

SamplingPlanner::SamplingPlanner(SamplingPlannerConfig config)
    : config_((config.validate(), std::move(config))), generator_(config_) {
  const std::size_t n = static_cast<std::size_t>(config_.primary_count() + config_.emergency_count());
  candidates_.resize(n);
  for (auto& c : candidates_) c.trajectory.states.resize(static_cast<std::size_t>(config_.horizon_steps() + 1));
  details_.info.resize(n);
  cost_done_.resize(n, 0);
  headings_.resize(n * static_cast<std::size_t>(config_.horizon_steps() + 1));
  family_.resize(n);
  off_road_.resize(n, -1);
  reach_.resize(n, -1);
}

void SamplingPlanner::check_road_boundary(const core::PlanningContext& ctx) {
  const RoadBoundaryCheck boundary(*ctx.drivable, ctx.vehicle, config_.checks.boundary_group_steps);
  const std::size_t stride = static_cast<std::size_t>(config_.horizon_steps() + 1);
  // Families of candidates close in space, in spatial order: per lateral target the primary
  // candidates by end velocity (s(t) grows with it at every step), then each emergency set by its
  // lateral target. Only candidates that passed feasibility take part.
  const auto run_family = [&](std::size_t m) {
    boundary.run(candidates_, headings_, stride, std::span<int>(family_.data(), m), off_road_);
  };
  const std::size_t nv = generator_.longitudinal_count();
  const std::size_t nl = generator_.lateral_targets().size();
  for (std::size_t i = 0; i < nl; ++i) {
    std::size_t m = 0;
    for (std::size_t j = 0; j < nv; ++j) {
      const std::size_t c = i * nv + j;
      if (details_.info[c].rejection != Rejection::none) continue;
      // insertion by the arc length reached at the horizon (at most a few dozen entries)
      std::size_t pos = m++;
      while (pos > 0 && details_.info[static_cast<std::size_t>(family_[pos - 1])].end_s_m > details_.info[c].end_s_m) {
        family_[pos] = family_[pos - 1];
        --pos;
      }
      family_[pos] = static_cast<int>(c);
    }
    run_family(m);
  }
  const std::size_t n_primary = nl * nv;
  const std::size_t n_set = (candidates_.size() - n_primary) / 2;
  for (std::size_t set = 0; set < 2 && n_set > 0; ++set) {
    std::size_t m = 0;
    for (std::size_t c = n_primary + set * n_set; c < n_primary + (set + 1) * n_set; ++c) {
      if (details_.info[c].rejection == Rejection::none) family_[m++] = static_cast<int>(c);
    }
    run_family(m);
  }
}

void SamplingPlanner::check(const core::PlanningContext& ctx) {
  const bool road = config_.checks.road_boundary && ctx.drivable != nullptr;
  const bool collision = config_.checks.preliminary_collision && ctx.risk != nullptr && ctx.predictions != nullptr &&
                         !ctx.predictions->obstacles.empty();
  // Order: feasibility, road boundary, preliminary collision check. A later check only runs when
  // the earlier ones pass, as a worse tier already decides the candidate. Feasibility ran step by
  // step while generating (CandidateGenerator::generate with limits).
  if (road) check_road_boundary(ctx);
  find_goal_reach(ctx);
  for (std::size_t i = 0; i < candidates_.size(); ++i) {
    core::Candidate& c = candidates_[i];
    CandidateInfo& info = details_.info[i];
    if (info.rejection == Rejection::none && road) {
      info.off_road_step = off_road_[i];
      // A trajectory ends where it meets the goal (the run succeeds there): leaving the road
      // after that state, past the map's last edge behind a goal near it, is no rejection.
      const bool goal_first = reach_[i] >= 0 && reach_[i] < info.off_road_step;
      if (info.off_road_step >= 0 && !goal_first) info.rejection = Rejection::off_road;
    }
    if (info.rejection == Rejection::none && collision) {
      const core::PreliminaryCheckResult r = ctx.risk->preliminary_check(c.trajectory);
      if (!r.pass) {
        info.rejection = Rejection::collision_check;
        info.collision_obstacle_id = r.obstacle_id;
      }
    }
    c.tier = tier_of(info.rejection);
    details_.rejections.add(info.rejection);
  }
}

void SamplingPlanner::find_goal_reach(const core::PlanningContext& ctx) {
  goal_in_reach_ = false;
  details_.goal_in_reach = false;
  std::fill(reach_.begin(), reach_.end(), -1);
  if (config_.cost.k_goal <= 0.0) {
    goal_reach_.prepare(nullptr);
    return;
  }
  goal_reach_.prepare(ctx.goal);
  if (!goal_reach_.active()) return;
  for (std::size_t i = 0; i < candidates_.size(); ++i) {
    // Runs before the road and collision checks: only the feasibility verdict is known.
    if (details_.info[i].rejection != Rejection::none) continue;
    reach_[i] = goal_reach_.first_state(candidates_[i].trajectory);
    if (reach_[i] >= 0) goal_in_reach_ = true;
  }
  details_.goal_in_reach = goal_in_reach_;
}

void SamplingPlanner::evaluate_bound(std::size_t i) {
  if (cost_done_[i] != 0) return;
  cost_done_[i] = 1;
  core::Candidate& c = candidates_[i];
  const CandidateInfo& info = details_.info[i];
  core::CostTerms& t = c.cost;
  t.risk = 0.0;
  t.boundary = info.rejection == Rejection::off_road
                   ? boundary_harm(c.trajectory.states[static_cast<std::size_t>(info.off_road_step)].v, config_.cost)
                   : 0.0;
  t.target = target_cost(c.trajectory, details_.desired_speed_mps);
  t.global_path = info.mean_abs_offset_m;
  // C_goal ranks valid candidates only: one that fails a check gains nothing by reaching the goal
  // (the selection compares candidates within a tier, so 0 for the others changes no order there).
  t.goal = c.tier == core::CandidateTier::valid ? goal_cost(goal_in_reach_, reach_[i], config_.horizon_steps()) : 0.0;
  total_cost(t, config_.cost);
}

void SamplingPlanner::evaluate_cost(std::size_t i, const core::PlanningContext& ctx, bool with_risk) {
  evaluate_bound(i);
  if (cost_done_[i] == 2) return;
  cost_done_[i] = 2;
  if (!with_risk) return;
  core::CostTerms& t = candidates_[i].cost;
  t.risk = ctx.risk->total(candidates_[i].trajectory);
  ++details_.risk_evaluations;
  // The lazy selection bounds a total from below by its terms without C_r.
  if (!(t.risk >= 0.0)) {
    throw std::logic_error("SamplingPlanner: risk model '" + std::string(ctx.risk->name()) + "' returned C_r = " +
                           std::to_string(t.risk) + " (must be >= 0)");
  }
  total_cost(t, config_.cost);
}

int SamplingPlanner::select(const core::PlanningContext& ctx, bool with_risk, core::PlanResult& result) {
  const std::size_t n_primary = static_cast<std::size_t>(details_.primary_count);
  const std::size_t n = candidates_.size();
  const bool lazy = with_risk && config_.selection.lazy_risk;
  // The least harmful of [lo, hi) (only `tier`, unless it is null): best tier first, then the least
  // k_r C_r + k_b C_b, then the total cost.
  const auto least_harmful = [&](std::size_t lo, std::size_t hi, const core::CandidateTier* tier) {
    const auto harm = [&](const core::Candidate& c) {
      return config_.cost.k_risk * c.cost.risk + config_.cost.k_boundary * c.cost.boundary;
    };
    int best = -1;
    for (std::size_t i = lo; i < hi; ++i) {
      if (tier != nullptr && candidates_[i].tier != *tier) continue;
      evaluate_cost(i, ctx, with_risk);
      if (best < 0) {
        best = static_cast<int>(i);
        continue;
      }
      const core::Candidate& a = candidates_[i];
      const core::Candidate& b = candidates_[static_cast<std::size_t>(best)];
      const double ra = harm(a), rb = harm(b);
      if (a.tier < b.tier || (a.tier == b.tier && (ra < rb || (ra == rb && a.cost.total < b.cost.total)))) {
        best = static_cast<int>(i);
      }
    }
    return best;
  };
  // The least total of the tier, the lowest index among equal totals. Lazily: in the order of the
  // totals without C_r (fl(k_r C_r + x) >= x, as rounding is monotone), until that bound exceeds
  // the best total; a candidate not reached cannot beat or tie it.
  const auto best_in = [&](std::size_t lo, std::size_t hi, core::CandidateTier tier) {
    // A tier that failed a check, with fallback_by_risk: the candidate that comes least close to
    // what it failed.
    if (tier != core::CandidateTier::valid && config_.selection.fallback_by_risk) return least_harmful(lo, hi, &tier);
    order_.clear();
    for (std::size_t i = lo; i < hi; ++i) {
      if (candidates_[i].tier != tier) continue;
      if (lazy) evaluate_bound(i);
      else evaluate_cost(i, ctx, with_risk);
      order_.push_back(static_cast<int>(i));
    }
    if (lazy) {
      std::sort(order_.begin(), order_.end(), [&](int a, int b) {
        const double ca = candidates_[static_cast<std::size_t>(a)].cost.total;
        const double cb = candidates_[static_cast<std::size_t>(b)].cost.total;
        return ca < cb || (ca == cb && a < b);
      });
    }
    int best = -1;
    double best_cost = kInf;
    for (const int i : order_) {
      const auto u = static_cast<std::size_t>(i);
      if (lazy) {
        if (best >= 0 && candidates_[u].cost.total > best_cost) break;
        evaluate_cost(u, ctx, with_risk);
      }
      const double c = candidates_[u].cost.total;
      if (best < 0 || c < best_cost || (c == best_cost && i < best)) {
        best = i;
        best_cost = c;
      }
    }
    return best;
  };
  for (int t = 0; t <= static_cast<int>(config_.selection.min_passing_tier); ++t) {
    const auto tier = static_cast<core::CandidateTier>(t);
    // Primary candidates first; the emergency ones compete with them only when configured.
    int best = best_in(0, config_.selection.emergency_in_primary ? n : n_primary, tier);
    if (best < 0 && !config_.selection.emergency_in_primary) best = best_in(n_primary, n, tier);
    if (best < 0) continue;
    const bool emergency = candidates_[static_cast<std::size_t>(best)].emergency;
    if (emergency) {
      result.status = core::PlanStatus::emergency;
      result.reason = std::string("emergency_candidate_") + std::string(core::to_string(tier));
    } else if (tier == core::CandidateTier::valid) {
      result.status = core::PlanStatus::ok;
    } else {
      result.status = core::PlanStatus::fallback;
      result.reason = "no_valid_candidate: best tier " + std::string(core::to_string(tier));
    }
    return best;
  }
  // Nothing passed: the least-risk emergency candidate (best tier first, then k_r C_r + k_b C_b,
  // then total cost); without emergency candidates the primary ones stand in.
  const int best = least_harmful(n > n_primary ? n_primary : 0, n, nullptr);
  result.status = core::PlanStatus::emergency;
  if (best >= 0 && candidates_[static_cast<std::size_t>(best)].tier == core::CandidateTier::infeasible) {
    // An infeasible candidate is not a motion: past its first infeasible step it holds the last
    // state (position fixed, speed kept). plan() brakes along the heading instead.
    result.reason = "no_feasible_candidate: braking";
    return -1;
  }
  result.reason = "no_candidate_passed";
  return best;
}

SamplingPlanner::Score SamplingPlanner::score(const core::PlanningContext& ctx, const core::Trajectory& tr) const {
  Score out;
  const FeasibilityLimits limits = FeasibilityLimits::from(ctx.vehicle, config_.feasibility);
  out.rejection = check_feasibility(tr, limits);
  if (out.rejection != Rejection::none) return out;
  const int reach = goal_reach_.active() ? goal_reach_.first_state(tr) : -1;
  if (config_.checks.road_boundary && ctx.drivable != nullptr) {
    // As in check(): the road ends for the trajectory where it meets the goal.
    const std::size_t last = reach >= 0 ? static_cast<std::size_t>(reach) + 1 : tr.states.size();
    for (std::size_t k = 1; k < last; ++k) {
      if (!ctx.drivable->contains(core::footprint(tr.states[k], ctx.vehicle.length_m, ctx.vehicle.width_m))) {
        out.rejection = Rejection::off_road;
        return out;
      }
    }
  }
  const bool with_risk = ctx.risk != nullptr && ctx.predictions != nullptr;
  if (with_risk && config_.checks.preliminary_collision && !ctx.predictions->obstacles.empty() &&
      !ctx.risk->preliminary_check(tr).pass) {
    out.rejection = Rejection::collision_check;
    return out;
  }
  core::CostTerms& t = out.cost;
  t.risk = with_risk ? ctx.risk->total(tr) : 0.0;
  t.boundary = 0.0;
  t.target = target_cost(tr, details_.desired_speed_mps);
  double sum = 0.0, hint = -1.0;
  int n = 0;
  for (std::size_t k = 1; k < tr.states.size() && ctx.reference != nullptr; ++k) {
    try {
      const core::FrenetPoint f = ctx.reference->to_frenet(core::Vec2(tr.states[k].x, tr.states[k].y), hint);
      sum += std::abs(f.d - generator_.offset_reference(f.s));
      hint = f.s;
      ++n;
    } catch (const core::FrenetDomainError&) {
      out.rejection = Rejection::frenet_domain;
      return out;
    }
  }
  t.global_path = n > 0 ? sum / n : 0.0;
  t.goal = goal_cost(goal_in_reach_, goal_in_reach_ ? reach : -1, config_.horizon_steps());
  total_cost(t, config_.cost);
  return out;
}

core::PlanResult SamplingPlanner::plan(const core::PlanningContext& ctx) {
  const auto t_start = Clock::now();
  if (ctx.reference == nullptr) throw std::invalid_argument("SamplingPlanner::plan: context.reference is null");
  core::PlanResult result;
  details_.rejections.clear();
  details_.selected = -1;
  details_.primary_count = config_.primary_count();
  const int steps = config_.horizon_steps();

  // The ego in the Frenet frame, warm-started from the last cycle on the same path.
  const bool warm = ctx.reference == last_reference_ && last_s_ >= 0.0 && ctx.ego.t_s >= last_t_;
  core::FrenetState fs;
  try {
    fs = ctx.reference->to_frenet(ctx.ego, warm ? last_s_ : -1.0);
  } catch (const core::FrenetDomainError& e) {
    result.trajectory = core::emergency_braking(ctx.ego, ctx.vehicle, steps, config_.sampling.dt_s);
    result.status = core::PlanStatus::failed;
    result.reason = std::string("ego_outside_reference_frame: ") + e.what();
    last_reference_ = nullptr;
    result.timings.total_ms = ms_since(t_start);
    return result;
  }
  last_reference_ = ctx.reference;
  last_s_ = fs.s;
  last_t_ = ctx.ego.t_s;
  const FrenetStart start = FrenetStart::from(fs);
  details_.low_speed = start.s_dot < config_.sampling.low_speed_threshold_mps;
  const FeasibilityLimits limits = FeasibilityLimits::from(ctx.vehicle, config_.feasibility);
  const double v_limit = limits.v_max_mps;
  const double v_now = std::max(fs.s_dot, 0.0);
  static const core::PlanningGoal kNoGoal;
  details_.target = select_goal_target(ctx.goal != nullptr ? *ctx.goal : kNoGoal, fs.s, v_now, ctx.ego.t_s, v_limit, ctx.vehicle.a_max_mps2, config_.cost);
  details_.desired_speed_mps = desired_speed(details_.target, fs.s, v_now, ctx.ego.t_s, v_limit, config_.cost);

  // 1. Candidates.
  // Feasibility is checked per step while converting (the generator stops at an infeasible step).
  generator_.generate(*ctx.reference, start, ctx.ego, ctx.vehicle, details_.target, candidates_, details_.info, &limits,
                      &headings_);
  result.timings.candidates_ms = ms_since(t_start);

  // The risk model is prepared once per cycle, before the preliminary checks and the costs use it.
  const bool with_risk = ctx.risk != nullptr && ctx.predictions != nullptr;
  double risk_ms = 0.0;
  if (with_risk) {
    const auto t_prepare = Clock::now();
    ctx.risk->prepare(*ctx.predictions, ctx.vehicle);
    risk_ms = ms_since(t_prepare);
  }

  // 2. Checks -> tiers (road boundary, preliminary collision).
  const auto t_checks = Clock::now();
  check(ctx);
  result.timings.checks_ms = ms_since(t_checks);

  // 3. Cost: every feasible candidate (the infeasible only when the fallback needs them); with
  // selection.lazy_risk, C_r only where the selection needs it.
  const auto t_cost = Clock::now();
  std::fill(cost_done_.begin(), cost_done_.end(), 0);
  details_.risk_evaluations = 0;
  const bool lazy = with_risk && config_.selection.lazy_risk;
  for (std::size_t i = 0; i < candidates_.size(); ++i) {
    if (candidates_[i].tier == core::CandidateTier::infeasible) {
      candidates_[i].cost = core::CostTerms{0.0, 0.0, 0.0, details_.info[i].mean_abs_offset_m, kInf};
    } else if (!lazy) {
      evaluate_cost(i, ctx, with_risk);
    }
  }
  // 4. Selection (may evaluate the cost of infeasible emergency candidates).
  const int best = select(ctx, with_risk, result);
  result.timings.risk_ms = risk_ms + ms_since(t_cost);
  details_.selected = best;
  const bool keep = config_.output.candidates && ctx.keep_candidates;
  if (lazy && keep) {
    // What the selection did not need: no risk was computed (NaN says so, rather than a bound).
    for (std::size_t i = 0; i < candidates_.size(); ++i) {
      if (cost_done_[i] == 2 || candidates_[i].tier == core::CandidateTier::infeasible) continue;
      evaluate_bound(i);
      candidates_[i].cost.risk = std::numeric_limits<double>::quiet_NaN();
      candidates_[i].cost.total = std::numeric_limits<double>::quiet_NaN();
    }
  }

  if (best >= 0) {
    result.trajectory = candidates_[static_cast<std::size_t>(best)].trajectory;
  } else {
    result.trajectory = core::emergency_braking(ctx.ego, ctx.vehicle, steps, config_.sampling.dt_s);
    if (result.reason.empty()) {
      result.status = core::PlanStatus::failed;
      result.reason = "no_candidate";
    }
  }
  if (keep) result.candidates = candidates_;
  result.timings.total_ms = ms_since(t_start);
  return result;
}

std::unique_ptr<SamplingPlanner> make_sampling_planner(const YAML::Node& node, std::string_view source) {
  return std::make_unique<SamplingPlanner>(sampling_planner_config_from_yaml(node, source));
}

std::unique_ptr<SamplingPlanner> make_sampling_planner_from_file(const std::string& path) {
  return std::make_unique<SamplingPlanner>(load_sampling_planner_config(path));
}

}  // namespace uap::planning
