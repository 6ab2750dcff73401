// The closed loop: replayed obstacles, perception, prediction, planning, execution, and the
// per-step collision / road / goal checks that decide the outcome.
#include "uap_sim/simulator.hpp"

#include "uap_core/collision.hpp"
#include "uap_core/enum_names.hpp"
#include "uap_core/occupancy.hpp"
#include "uap_scenario/goal.hpp"
#include "uap_scenario/routing.hpp"
#include "uap_sim/prediction_memo.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <variant>

namespace uap::sim {

namespace {
constexpr core::EnumName<Outcome> kOutcomeNames[] = {{Outcome::success, "success"},
                                                     {Outcome::late, "late"},
                                                     {Outcome::collision, "collision"},
                                                     {Outcome::off_road, "off_road"},
                                                     {Outcome::timeout, "timeout"}};
}  // namespace

std::string_view to_string(Outcome o) { return core::enum_name(kOutcomeNames, o, "timeout"); }

Outcome parse_outcome(std::string_view s) {
  if (const auto o = core::enum_from_name(kOutcomeNames, s)) return *o;
  throw std::invalid_argument("unknown outcome '" + std::string(s) + "'");
}

core::State initial_ego_state(const scenario::Scenario& sc, const scenario::PlanningProblem& p) {
  return scenario::to_state(p.initial_state, p.initial_state.time_step * sc.dt);
}

core::PlanningGoal planning_goal(const scenario::Scenario& sc, const scenario::PlanningProblem& p,
                                 const core::ReferencePath* reference) {
  core::PlanningGoal g = scenario::planning_goal(sc, p);
  if (reference != nullptr) g.project(*reference);
  return g;
}

namespace {

/// Who hit whom: the obstacle's centre behind the ego's, moving faster along the ego's heading
/// (or the ego standing): replayed traffic ran into the ego.
std::string collision_cause(const core::State& ego, const WorldObstacle& w) {
  const core::Vec2 h(std::cos(ego.yaw), std::sin(ego.yaw));
  const core::Vec2 rel(w.state.x - ego.x, w.state.y - ego.y);
  const double along = rel.dot(h);
  const double across = std::abs(rel.x() * h.y() - rel.y() * h.x());
  const double closing = w.state.v * std::cos(w.state.yaw - ego.yaw) - ego.v;
  if (std::abs(ego.v) < 0.1) return "hit_while_standing";
  if (along < 0.0 && std::abs(along) >= across && closing > 0.0) return "rear_ended";
  return "ego_at_fault";
}

}  // namespace

struct ClosedLoop::Fixtures {
  core::DrivableArea drivable;
  std::optional<core::ReferencePath> reference;
  core::PlanningGoal goal;
  int goal_hi_max = 0;
  std::string setup_error;
  std::vector<std::vector<WorldObstacle>> world;     // index step - first_step
  std::vector<std::vector<core::Polygon2>> polygons;  // non-rectangle shapes (empty polygon for boxes)
  std::vector<WorldObstacle> empty;
};

ClosedLoop::ClosedLoop(const scenario::Scenario& sc, int planning_problem_id, SimulationConfig config)
    : scenario_(&sc), problem_(nullptr), config_(std::move(config)), fx_(std::make_unique<Fixtures>()) {
  for (const auto& p : sc.planning_problems) {
    if (p.id == planning_problem_id || planning_problem_id < 0) {
      problem_ = &p;
      break;
    }
  }
  if (problem_ == nullptr) {
    throw std::invalid_argument("scenario " + sc.benchmark_id + ": no planning problem " +
                                std::to_string(planning_problem_id));
  }
  const core::State ego0 = initial_ego_state(sc, *problem_);
  const core::OrientedBox ego_box = core::footprint(ego0, config_.vehicle.length_m, config_.vehicle.width_m);
  fx_->drivable = scenario::drivable_area(sc, &ego_box);
  // Goal and route errors are kept with their message (the evaluation skips with it).
  if (problem_->goals.empty()) {
    // The format requires at least one goal state; without one, no outcome means success.
    fx_->setup_error = "no goal state (CommonRoad requires at least one): nothing defines success";
  }
  if (fx_->setup_error.empty()) {
    try {
      fx_->goal = scenario::planning_goal(sc, *problem_);
    } catch (const std::exception& e) {
      fx_->setup_error = std::string("goal: ") + e.what();
    }
  }
  if (fx_->setup_error.empty()) {
    const std::optional<scenario::Route> route = scenario::find_route(sc, *problem_);
    if (!route) {
      fx_->setup_error = "no route from the initial state of planning problem " + std::to_string(problem_->id) +
                         " to its goal" + (problem_->goals.empty() ? "" : " lanelets");
    } else {
      try {
        fx_->reference = scenario::reference_path(*route);
      } catch (const std::exception& e) {
        fx_->setup_error = std::string("reference path of the route: ") + e.what();
      }
    }
  }
  if (fx_->reference) fx_->goal.project(*fx_->reference);
  first_step_ = problem_->initial_state.time_step;
  int goal_hi = first_step_;
  for (const auto& g : problem_->goals) goal_hi = std::max(goal_hi, g.time_step.hi);
  fx_->goal_hi_max = goal_hi;
  int traffic_end = -1;
  for (const auto& o : sc.obstacles) {
    if (o.role == scenario::ObstacleRole::dynamic_obstacle && o.initial_state) traffic_end = std::max(traffic_end, o.last_step());
  }
  limit_step_ = goal_hi + config_.extra_steps;
  if (config_.stop_at_traffic_end && traffic_end >= 0 && traffic_end < limit_step_) {
    limit_step_ = std::max(goal_hi, traffic_end);
  }
  const int n = limit_step_ - first_step_ + 1;
  fx_->world.assign(static_cast<std::size_t>(std::max(n, 0)), {});
  fx_->polygons.assign(fx_->world.size(), {});
  for (const auto& o : sc.obstacles) {
    if (o.role != scenario::ObstacleRole::dynamic_obstacle && o.role != scenario::ObstacleRole::static_obstacle) continue;
    if (!o.initial_state) continue;
    // A recording of the ego itself (several CommonRoad files keep the ego as an obstacle): at the
    // initial step its footprint overlaps the ego's, heading within kDuplicateYaw, centre within
    // one ego length. Dropped, with a note in the run's record.
    if (const auto st0 = o.role == scenario::ObstacleRole::static_obstacle ? o.initial_state : o.state_at(first_step_)) {
      const core::State s0 = scenario::to_state(*st0, first_step_ * sc.dt);
      constexpr double kDuplicateYaw = 0.35;
      if (std::abs(core::wrap_angle(s0.yaw - ego0.yaw)) <= kDuplicateYaw &&
          std::hypot(s0.x - ego0.x, s0.y - ego0.y) <= config_.vehicle.length_m &&
          core::boxes_overlap(ego_box, core::footprint(s0, o.length(), o.width()))) {
        notes_.push_back("obstacle " + std::to_string(o.id) + " duplicates the ego's initial state (dropped)");
        continue;
      }
    }
    const bool is_static = o.role == scenario::ObstacleRole::static_obstacle;
    const bool is_rect = std::holds_alternative<scenario::Rectangle>(o.shape);
    for (int k = first_step_; k <= limit_step_; ++k) {
      const auto st = is_static ? o.initial_state : o.state_at(k);
      if (!st) continue;
      WorldObstacle w;
      w.id = o.id;
      w.type = o.type;
      w.is_static = is_static;
      w.length_m = o.length();
      w.width_m = o.width();
      w.state = scenario::to_state(*st, k * sc.dt);
      if (const auto* r = std::get_if<scenario::Rectangle>(&o.shape)) {
        // A rectangle may be offset / rotated inside the obstacle frame.
        const core::Vec2 off(r->center.x() * std::cos(w.state.yaw) - r->center.y() * std::sin(w.state.yaw),
                             r->center.x() * std::sin(w.state.yaw) + r->center.y() * std::cos(w.state.yaw));
        w.state.x += off.x();
        w.state.y += off.y();
        w.state.yaw += r->orientation;
      }
      const auto idx = static_cast<std::size_t>(k - first_step_);
      fx_->world[idx].push_back(w);
      fx_->polygons[idx].push_back(is_rect ? core::Polygon2{} : scenario::shape_polygon(o.shape, st->position, st->orientation));
    }
  }
}

ClosedLoop::~ClosedLoop() = default;

const std::vector<WorldObstacle>& ClosedLoop::world_at(int step) const {
  if (step < first_step_ || step > limit_step_) return fx_->empty;
  return fx_->world[static_cast<std::size_t>(step - first_step_)];
}
const core::DrivableArea& ClosedLoop::drivable() const { return fx_->drivable; }
const core::ReferencePath* ClosedLoop::reference() const { return fx_->reference ? &*fx_->reference : nullptr; }
const core::PlanningGoal& ClosedLoop::goal() const { return fx_->goal; }
const std::string& ClosedLoop::setup_error() const { return fx_->setup_error; }

ClosedLoop::Check ClosedLoop::check(const core::State& ego, int step) const {
  Check c;
  const core::OrientedBox box = core::footprint(ego, config_.vehicle.length_m, config_.vehicle.width_m);
  const double r_ego = 0.5 * std::hypot(config_.vehicle.length_m, config_.vehicle.width_m);
  if (step >= first_step_ && step <= limit_step_) {
    const auto idx = static_cast<std::size_t>(step - first_step_);
    const auto& world = fx_->world[idx];
    const auto& polys = fx_->polygons[idx];
    for (std::size_t i = 0; i < world.size(); ++i) {
      const auto& w = world[i];
      const double r = 0.5 * std::hypot(w.length_m, w.width_m) + r_ego;
      if (std::hypot(w.state.x - ego.x, w.state.y - ego.y) > r + 1e-6) continue;
      const bool hit = polys[i].empty() ? core::boxes_overlap(box, core::footprint(w.state, w.length_m, w.width_m))
                                        : core::polygons_intersect(box.polygon(), polys[i]);
      if (hit && (!c.collision || w.id < c.obstacle_id)) {
        c.collision = true;
        c.obstacle_id = w.id;
        c.cause = collision_cause(ego, w);
      }
    }
  }
  c.off_road = !fx_->drivable.empty() && !fx_->drivable.contains(box);
  return c;
}

bool ClosedLoop::start_overhang_tolerated(const core::State& ego) const {
  if (fx_->drivable.empty()) return false;
  const core::VehicleParameters& v = config_.vehicle;
  // The footprint from the rear axle forwards (the rear overhang cut off) ...
  const double front = 0.5 * v.length_m, rear = std::min(v.rear_axle_m, 0.5 * v.length_m);
  const core::Vec2 h(std::cos(ego.yaw), std::sin(ego.yaw));
  const core::Vec2 c = core::Vec2(ego.x, ego.y) + 0.5 * (front - rear) * h;
  const core::OrientedBox cut{c, ego.yaw, front + rear, v.width_m};
  // ... or the whole footprint shrunk by kStartTolerance on every side.
  const core::OrientedBox shrunk{core::Vec2(ego.x, ego.y), ego.yaw, v.length_m - 2.0 * kStartTolerance_m,
                                 v.width_m - 2.0 * kStartTolerance_m};
  return fx_->drivable.contains(cut) || fx_->drivable.contains(shrunk);
}

SimulationResult ClosedLoop::run(core::TrajectoryPlanner& planner, core::Predictor* predictor,
                                 core::RiskModel* risk, const PerceptionConfig& perception_config,
                                 const StepObserver& observer, const GroundTruthRisk* ground_truth) const {
  SimulationResult res;
  res.limit_step = limit_step_;
  const double dt = scenario_->dt;
  Perception perception(perception_config);
  core::State ego = initial_ego_state(*scenario_, *problem_);
  const core::PredictionSet empty_predictions;
  const auto* memo = dynamic_cast<const MemoizedPredictor*>(predictor);
  double speed_sum = 0.0;
  int speed_n = 0;
  const core::PlanningGoal& goal = fx_->goal;
  GoalApproach& approach = res.approach;
  bool entered = false;
  const bool start_tolerated = start_overhang_tolerated(ego);
  for (int k = first_step_;; ++k) {
    ego.t_s = k * dt;
    res.driven.states.push_back(ego);
    speed_sum += ego.v;
    ++speed_n;
    StepRecord rec;
    rec.step = k;
    rec.ego = ego;
    rec.present = static_cast<int>(world_at(k).size());

    Check c = check(ego, k);
    // A start tolerated with its rear overhang (or < 5 cm) off the map stays tolerated until the
    // whole footprint has been on the road once.
    if (!entered && c.off_road && start_tolerated && start_overhang_tolerated(ego)) c.off_road = false;
    if (!c.off_road) entered = true;
    // The closest approach to any goal state: distance to its area, then the fewest failing conditions.
    for (std::size_t i = 0; i < goal.states.size(); ++i) {
      const core::GoalConditions gc = goal.conditions(i, ego, k);
      const double dist = gc.position ? 0.0 : goal.states[i].position_distance(core::Vec2(ego.x, ego.y));
      if (dist < approach.distance_m - 1e-9 ||
          (std::abs(dist - approach.distance_m) <= 1e-9 && gc.failing() < approach.failing)) {
        approach.distance_m = dist;
        approach.failing = gc.failing();
        approach.goal_index = static_cast<int>(i);
        approach.step = k;
        approach.failed = core::failing_conditions(gc);
      }
    }
    bool done = false;
    if (c.collision) {
      res.outcome = Outcome::collision;
      res.collision_obstacle = c.obstacle_id;
      res.failure_cause = c.cause;
      done = true;
    } else if (c.off_road) {
      res.outcome = Outcome::off_road;
      res.failure_cause = "off_road";
      done = true;
    } else {
      const core::GoalCheck g = goal.check(ego, k);
      if (g.reached) {
        res.outcome = Outcome::success;
        res.goal_index = g.goal_index;
        done = true;
      } else if (g.position_ok && k > fx_->goal_hi_max) {
        res.outcome = Outcome::late;
        res.failure_cause = "late";
        done = true;
      } else if (k >= limit_step_) {
        res.outcome = Outcome::timeout;
        // Why: never in the area, or in it with the orientation / velocity / time wrong.
        const std::string& f = approach.failed;
        res.failure_cause = approach.distance_m > 0.0                 ? "never_reached"
                            : f.find("orientation") != std::string::npos ? "orientation"
                            : f.find("velocity") != std::string::npos    ? "velocity"
                                                                          : "missed_in_time";
        done = true;
      }
    }
    if (done) {
      res.outcome_step = k;
      if (res.outcome == Outcome::success || res.outcome == Outcome::late) res.time_to_goal_s = (k - first_step_) * dt;
      res.steps.push_back(rec);
      if (observer) observer(rec, {}, nullptr);
      break;
    }

    const auto t_start = std::chrono::steady_clock::now();
    const std::vector<core::ObservedObstacle> observed = perception.observe(k, ego, world_at(k));
    core::PredictionSet predictions;
    // A prediction taken from a memo shared with other runs is charged what computing it cost.
    double reuse_correction_ms = 0.0;
    if (predictor != nullptr) {
      const auto t_predict = std::chrono::steady_clock::now();
      predictions = predictor->predict(observed, ego.t_s, config_.horizon_steps, dt);
      if (memo != nullptr) {
        if (const std::optional<double> reused = memo->last_reused_ms()) {
          reuse_correction_ms =
              *reused - std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_predict).count();
        }
      }
    } else {
      predictions.t0_s = ego.t_s;
      predictions.dt_s = dt;
    }
    core::PlanningContext ctx;
    ctx.ego = ego;
    ctx.vehicle = config_.vehicle;
    ctx.reference = reference();
    ctx.drivable = &fx_->drivable;
    ctx.predictions = &predictions;
    ctx.risk = risk;
    ctx.goal = &fx_->goal;
    const bool record = config_.record_plans_every > 0 && (k - first_step_) % config_.record_plans_every == 0;
    ctx.keep_candidates = record || static_cast<bool>(observer);
    const core::PlanResult plan = planner.plan(ctx);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_start).count() + reuse_correction_ms;
    (void)empty_predictions;

    rec.plan_ms = ms;
    rec.status = plan.status;
    rec.reason = plan.reason;
    rec.observed = static_cast<int>(observed.size());
    rec.observed_ids.reserve(observed.size());
    for (const auto& o : observed) rec.observed_ids.push_back(o.id);
    if (config_.risk_curves && risk != nullptr && !plan.trajectory.empty()) {
      rec.risk_prediction = risk->evaluate(plan.trajectory, config_.vehicle, predictions).total;
    }
    if (config_.risk_curves && ground_truth != nullptr && ground_truth->model != nullptr && ground_truth->futures && !plan.trajectory.empty()) {
      const core::PredictionSet truth = ground_truth->futures(ego.t_s, config_.horizon_steps, dt);
      rec.risk_ground_truth = ground_truth->model->evaluate(plan.trajectory, config_.vehicle, truth).total;
    }
    if (record) {
      rec.snapshot = std::make_shared<const StepSnapshot>(StepSnapshot{predictions, plan});
    }
    res.plan_ms.push_back(ms);
    res.steps.push_back(rec);
    if (observer) observer(rec, observed, &plan);

    core::State next;
    if (plan.trajectory.states.size() >= 2) {
      next = plan.trajectory.states[1];
    } else {
      // No usable plan: the ego keeps its speed and heading for one step.
      next = ego;
      next.x += ego.v * std::cos(ego.yaw) * dt;
      next.y += ego.v * std::sin(ego.yaw) * dt;
    }
    ego = next;
  }
  res.mean_speed_mps = speed_n > 0 ? speed_sum / speed_n : 0.0;
  res.planned_steps = static_cast<int>(res.plan_ms.size());
  if (!res.plan_ms.empty()) {
    double s = 0.0;
    for (const double v : res.plan_ms) {
      s += v;
      res.plan_ms_max = std::max(res.plan_ms_max, v);
    }
    res.plan_ms_mean = s / static_cast<double>(res.plan_ms.size());
  }
  return res;
}

}  // namespace uap::sim
