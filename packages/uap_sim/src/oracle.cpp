// The oracle predictor: recorded futures with a small fixed covariance (static obstacles: where
// they stand, at every step; past the end of a recording, its last velocity).
#include "uap_sim/oracle.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace uap::sim {

core::Mat2 OraclePredictor::default_covariance() { return core::Mat2::Identity() * 0.01; }

OraclePredictor::OraclePredictor(const scenario::Scenario& scenario, core::Mat2 covariance)
    : scenario_(&scenario), covariance_(covariance) {
  if (const char* problem = core::covariance_problem(covariance_)) {
    throw std::invalid_argument(std::string("OraclePredictor: the covariance ") + problem);
  }
  for (const auto& o : scenario.obstacles) {
    if (known(o)) by_id_.emplace(o.id, &o);
  }
}

bool OraclePredictor::known(const scenario::Obstacle& o) {
  return (o.role == scenario::ObstacleRole::dynamic_obstacle || o.role == scenario::ObstacleRole::static_obstacle) &&
         o.initial_state.has_value();
}

bool OraclePredictor::add(core::PredictionSet& set, const scenario::Obstacle& o, int k0, int horizon_steps) const {
  const bool is_static = o.role == scenario::ObstacleRole::static_obstacle;
  const auto state = [&](int k) { return is_static ? o.initial_state : o.state_at(k); };
  const auto now = state(k0);
  if (!now) return false;
  core::ObstaclePrediction p(o.id, o.type, o.length(), o.width(), 1, 1, horizon_steps);
  p.set_weight(0, 0, 1.0);
  p.set_initial_heading(now->orientation);
  p.set_initial_speed(std::abs(now->velocity));
  scenario::ObstacleState last = *now;
  const double dt = scenario_->dt;
  for (int t = 0; t < horizon_steps; ++t) {
    if (const auto s = state(k0 + t + 1)) {
      last = *s;
    } else {
      // Past the end of its recording the obstacle drives on at its last velocity: it leaves the
      // map there; it does not stop (a standing phantom at the map's edge blocked goals near it,
      // USA_US101-2_1_T-1).
      last.position += last.velocity * dt * core::Vec2(std::cos(last.orientation), std::sin(last.orientation));
    }
    core::Gaussian2& g = p.at(0, 0, t);
    g.mean = last.position;
    g.cov = covariance_;
  }
  set.obstacles.push_back(std::move(p));
  return true;
}

core::PredictionSet OraclePredictor::predict(const std::vector<core::ObservedObstacle>& observed, double t0_s,
                                             int horizon_steps, double dt_s) {
  if (horizon_steps < 1 || !(dt_s > 0.0)) throw std::invalid_argument("OraclePredictor: need horizon_steps >= 1, dt > 0");
  core::PredictionSet set;
  set.t0_s = t0_s;
  set.dt_s = dt_s;
  const int k0 = static_cast<int>(std::lround(t0_s / scenario_->dt));
  for (const auto& ob : observed) {
    const auto it = by_id_.find(ob.id);
    if (it != by_id_.end()) (void)add(set, *it->second, k0, horizon_steps);
  }
  return set;
}

core::PredictionSet OraclePredictor::predict_all(double t0_s, int horizon_steps, double dt_s) const {
  if (horizon_steps < 1 || !(dt_s > 0.0)) throw std::invalid_argument("OraclePredictor: need horizon_steps >= 1, dt > 0");
  core::PredictionSet set;
  set.t0_s = t0_s;
  set.dt_s = dt_s;
  const int k0 = static_cast<int>(std::lround(t0_s / scenario_->dt));
  for (const auto& o : scenario_->obstacles) {
    if (known(o)) (void)add(set, o, k0, horizon_steps);
  }
  return set;
}

}  // namespace uap::sim
