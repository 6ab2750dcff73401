// uap_core <-> uap_msgs conversions; checks on the way back name the message and the field.
#include "uap_dds/convert.hpp"

#include <string>
#include <vector>

namespace uap::dds {
namespace {

constexpr int kObstacleTypes = static_cast<int>(core::ObstacleType::median_strip) + 1;
constexpr int kPlanStatuses = static_cast<int>(core::PlanStatus::failed) + 1;

core::ObstacleType obstacle_type(int v, const std::string& where) {
  if (v < 0 || v >= kObstacleTypes) {
    throw MessageError(where + ": obstacle type " + std::to_string(v) + " is out of range [0, " +
                       std::to_string(kObstacleTypes - 1) + "]");
  }
  return static_cast<core::ObstacleType>(v);
}

// The conversions as function objects, for the sequences of a message.
constexpr auto kToMsg = [](const auto& value) { return to_msg(value); };
constexpr auto kFromMsg = [](const auto& msg) { return from_msg(msg); };

/// Each element of `from` through `convert` (kToMsg or kFromMsg), in order.
template <class From, class Convert>
auto converted(const std::vector<From>& from, Convert convert) {
  std::vector<decltype(convert(from.front()))> to;
  to.reserve(from.size());
  for (const auto& x : from) to.push_back(convert(x));
  return to;
}

}  // namespace

uap_msgs::VehicleState to_msg(const core::State& s) {
  uap_msgs::VehicleState m;
  m.t_s(s.t_s);
  m.x(s.x);
  m.y(s.y);
  m.yaw(s.yaw);
  m.v(s.v);
  m.a(s.a);
  m.curvature(s.curvature);
  return m;
}

core::State from_msg(const uap_msgs::VehicleState& m) {
  return {.t_s = m.t_s(), .x = m.x(), .y = m.y(), .yaw = m.yaw(), .v = m.v(), .a = m.a(), .curvature = m.curvature()};
}

uap_msgs::ObservedSample to_msg(const core::ObservedSample& s) {
  uap_msgs::ObservedSample m;
  m.step(s.step);
  m.observed(s.observed);
  m.state(to_msg(s.state));
  return m;
}

core::ObservedSample from_msg(const uap_msgs::ObservedSample& m) {
  return {.step = m.step(), .observed = m.observed(), .state = from_msg(m.state())};
}

uap_msgs::ObservedObstacle to_msg(const core::ObservedObstacle& o) {
  uap_msgs::ObservedObstacle m;
  m.id(o.id);
  m.type(static_cast<int32_t>(o.type));
  m.length_m(o.length_m);
  m.width_m(o.width_m);
  m.history(converted(o.history, kToMsg));
  return m;
}

core::ObservedObstacle from_msg(const uap_msgs::ObservedObstacle& m) {
  return {.id = m.id(),
          .type = obstacle_type(m.type(), "Observation: obstacle " + std::to_string(m.id())),
          .length_m = m.length_m(),
          .width_m = m.width_m(),
          .history = converted(m.history(), kFromMsg)};
}

uap_msgs::Observation to_msg(const CycleInput& in) {
  uap_msgs::Observation m;
  m.cycle(in.cycle);
  m.step(in.step);
  m.finished(false);
  m.t0_s(in.t0_s);
  m.horizon_steps(in.horizon_steps);
  m.dt_s(in.dt_s);
  m.ego(to_msg(in.ego));
  m.obstacles(converted(in.obstacles, kToMsg));
  return m;
}

CycleInput from_msg(const uap_msgs::Observation& m) {
  if (m.horizon_steps() < 0) {
    throw MessageError("Observation of cycle " + std::to_string(m.cycle()) + ": horizon_steps " +
                       std::to_string(m.horizon_steps()) + " is negative");
  }
  if (!(m.dt_s() > 0.0)) {
    throw MessageError("Observation of cycle " + std::to_string(m.cycle()) + ": dt_s " + std::to_string(m.dt_s()) +
                       " is not positive");
  }
  return {.cycle = m.cycle(),
          .step = m.step(),
          .t0_s = m.t0_s(),
          .horizon_steps = m.horizon_steps(),
          .dt_s = m.dt_s(),
          .ego = from_msg(m.ego()),
          .obstacles = converted(m.obstacles(), kFromMsg)};
}

uap_msgs::ObstaclePrediction to_msg(const core::ObstaclePrediction& p) {
  uap_msgs::ObstaclePrediction m;
  m.obstacle_id(p.obstacle_id());
  m.type(static_cast<int32_t>(p.type()));
  m.length_m(p.length_m());
  m.width_m(p.width_m());
  m.members(p.members());
  m.modes(p.modes());
  m.steps(p.steps());
  m.initial_heading(p.initial_heading());
  m.initial_speed(p.initial_speed());
  auto& w = m.weights();
  w.reserve(static_cast<std::size_t>(p.members() * p.modes()));
  auto& g = m.gaussians();
  g.reserve(static_cast<std::size_t>(p.members() * p.modes() * p.steps()) * 6);
  for (int mm = 0; mm < p.members(); ++mm) {
    for (int k = 0; k < p.modes(); ++k) {
      w.push_back(p.weight(mm, k));
      for (int t = 0; t < p.steps(); ++t) {
        const core::Gaussian2& x = p.at(mm, k, t);
        g.insert(g.end(), {x.mean.x(), x.mean.y(), x.cov(0, 0), x.cov(0, 1), x.cov(1, 0), x.cov(1, 1)});
      }
    }
  }
  return m;
}

core::ObstaclePrediction from_msg(const uap_msgs::ObstaclePrediction& m) {
  const std::string where = "PredictionSet: obstacle " + std::to_string(m.obstacle_id());
  // The sizes ObstaclePrediction accepts; checked here so that a peer's zero gives MessageError, not
  // the constructor's std::invalid_argument (found by fuzz_dds_convert).
  if (m.members() < 1 || m.modes() < 1 || m.steps() < 0) {
    throw MessageError(where + ": bad size (members " + std::to_string(m.members()) + ", modes " +
                       std::to_string(m.modes()) + ", steps " + std::to_string(m.steps()) +
                       "; needs members >= 1, modes >= 1, steps >= 0)");
  }
  const std::size_t mk = static_cast<std::size_t>(m.members()) * static_cast<std::size_t>(m.modes());
  if (m.weights().size() != mk) {
    throw MessageError(where + ": " + std::to_string(m.weights().size()) + " weights for " + std::to_string(m.members()) +
                       " members x " + std::to_string(m.modes()) + " modes");
  }
  if (m.gaussians().size() != mk * static_cast<std::size_t>(m.steps()) * 6) {
    throw MessageError(where + ": " + std::to_string(m.gaussians().size()) + " Gaussian values, expected 6 x " +
                       std::to_string(m.members()) + " members x " + std::to_string(m.modes()) + " modes x " +
                       std::to_string(m.steps()) + " steps");
  }
  core::ObstaclePrediction p(m.obstacle_id(), obstacle_type(m.type(), where), m.length_m(), m.width_m(), m.members(),
                             m.modes(), m.steps());
  p.set_initial_heading(m.initial_heading());
  p.set_initial_speed(m.initial_speed());
  const double* g = m.gaussians().data();
  std::size_t w = 0;
  for (int mm = 0; mm < m.members(); ++mm) {
    for (int k = 0; k < m.modes(); ++k) {
      p.set_weight(mm, k, m.weights()[w++]);
      for (int t = 0; t < m.steps(); ++t, g += 6) {
        core::Gaussian2& x = p.at(mm, k, t);
        x.mean = core::Vec2(g[0], g[1]);
        x.cov << g[2], g[3], g[4], g[5];
      }
    }
  }
  return p;
}

uap_msgs::PredictionSet to_msg(const core::PredictionSet& p, int cycle, int step) {
  uap_msgs::PredictionSet m;
  m.cycle(cycle);
  m.step(step);
  m.t0_s(p.t0_s);
  m.dt_s(p.dt_s);
  m.age_s(p.age_s);
  m.obstacles(converted(p.obstacles, kToMsg));
  return m;
}

core::PredictionSet from_msg(const uap_msgs::PredictionSet& m) {
  return {.t0_s = m.t0_s(), .dt_s = m.dt_s(), .obstacles = converted(m.obstacles(), kFromMsg), .age_s = m.age_s()};
}

uap_msgs::PlannedTrajectory to_msg(const CycleOutput& out) {
  uap_msgs::PlannedTrajectory m;
  m.cycle(out.cycle);
  m.step(out.step);
  m.status(static_cast<int32_t>(out.status));
  m.reason(out.reason);
  m.error(out.error);
  m.dt_s(out.trajectory.dt_s);
  m.states(converted(out.trajectory.states, kToMsg));
  m.total_ms(out.timings.total_ms);
  m.candidates_ms(out.timings.candidates_ms);
  m.checks_ms(out.timings.checks_ms);
  m.risk_ms(out.timings.risk_ms);
  m.refine_ms(out.timings.refine_ms);
  m.has_risk(out.has_risk);
  m.risk_prediction(out.risk_prediction);
  m.prediction_aged(out.prediction_aged);
  m.prediction_age_s(out.prediction_age_s);
  return m;
}

CycleOutput from_msg(const uap_msgs::PlannedTrajectory& m) {
  if (m.status() < 0 || m.status() >= kPlanStatuses) {
    throw MessageError("PlannedTrajectory of cycle " + std::to_string(m.cycle()) + ": status " +
                       std::to_string(m.status()) + " is out of range [0, " + std::to_string(kPlanStatuses - 1) + "]");
  }
  return {.cycle = m.cycle(),
          .step = m.step(),
          .status = static_cast<core::PlanStatus>(m.status()),
          .reason = m.reason(),
          .error = m.error(),
          .trajectory = {.dt_s = m.dt_s(), .states = converted(m.states(), kFromMsg)},
          .timings = {.total_ms = m.total_ms(),
                      .candidates_ms = m.candidates_ms(),
                      .checks_ms = m.checks_ms(),
                      .risk_ms = m.risk_ms(),
                      .refine_ms = m.refine_ms()},
          .has_risk = m.has_risk(),
          .risk_prediction = m.risk_prediction(),
          .prediction_aged = m.prediction_aged(),
          .prediction_age_s = m.prediction_age_s()};
}

}  // namespace uap::dds
