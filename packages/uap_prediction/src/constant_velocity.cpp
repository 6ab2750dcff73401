// The constant-velocity baseline predictor.
#include "uap_prediction/constant_velocity.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace uap::prediction {

ConstantVelocityPredictor::ConstantVelocityPredictor(core::Mat2 covariance) : covariance_(covariance) {
  if (const char* problem = core::covariance_problem(covariance_)) {
    throw std::invalid_argument(std::string("ConstantVelocityPredictor: the covariance ") + problem);
  }
}

core::PredictionSet ConstantVelocityPredictor::predict(const std::vector<core::ObservedObstacle>& observed,
                                                       double t0_s, int horizon_steps, double dt_s) {
  if (horizon_steps < 1 || !(dt_s > 0.0) || !std::isfinite(t0_s)) {
    throw std::invalid_argument("ConstantVelocityPredictor: need horizon_steps >= 1, dt > 0 and a finite t0");
  }
  core::PredictionSet set;
  set.t0_s = t0_s;
  set.dt_s = dt_s;
  set.obstacles.reserve(observed.size());
  for (const core::ObservedObstacle& o : observed) {
    const core::ObservedSample* last = nullptr;
    for (auto it = o.history.rbegin(); it != o.history.rend(); ++it) {
      if (it->observed) {
        last = &*it;
        break;
      }
    }
    if (last == nullptr) continue;
    const core::State& s = last->state;
    if (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.yaw) || !std::isfinite(s.v) ||
        !std::isfinite(s.t_s)) {
      throw std::invalid_argument("ConstantVelocityPredictor: obstacle " + std::to_string(o.id) +
                                  " has a non-finite observed state at step " + std::to_string(last->step));
    }
    core::ObstaclePrediction p(o.id, o.type, o.length_m, o.width_m, 1, 1, horizon_steps);
    p.set_weight(0, 0, 1.0);
    p.set_initial_heading(s.yaw);
    p.set_initial_speed(std::abs(s.v));
    const core::Vec2 velocity(s.v * std::cos(s.yaw), s.v * std::sin(s.yaw));
    for (int t = 0; t < horizon_steps; ++t) {
      const double tau = t0_s + (t + 1) * dt_s - s.t_s;  // from the latest observation
      core::Gaussian2& g = p.at(0, 0, t);
      g.mean = core::Vec2(s.x, s.y) + tau * velocity;
      g.cov = covariance_;
    }
    set.obstacles.push_back(std::move(p));
  }
  return set;
}

}  // namespace uap::prediction
