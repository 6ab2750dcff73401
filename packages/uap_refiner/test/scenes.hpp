// Test scenes of the refiner: a straight reference path, straight warm starts and obstacles with
// constant or random Gaussian predictions (shared by the tests and the benchmark).
#pragma once

#include "uap_core/planner.hpp"
#include "uap_core/prediction.hpp"
#include "uap_core/reference_path.hpp"

#include <cmath>
#include <random>
#include <vector>

namespace uap::refiner::test {

inline core::ReferencePath straight_path() {
  return core::ReferencePath(std::vector<core::Vec2>{{-50.0, 0.0}, {400.0, 0.0}});
}

/// Constant speed along +x from (0, y0) for `steps` steps.
inline core::Trajectory straight_warm_start(double v, int steps, double y0 = 0.0, double dt = 0.1) {
  core::Trajectory t;
  t.dt_s = dt;
  for (int k = 0; k <= steps; ++k) {
    core::State s;
    s.t_s = k * dt;
    s.x = v * k * dt;
    s.y = y0;
    s.v = v;
    t.states.push_back(s);
  }
  return t;
}

/// An obstacle standing at `p` for the whole horizon (one member, one mode).
inline core::ObstaclePrediction static_obstacle(int id, core::Vec2 p, int steps, double var = 0.1) {
  core::ObstaclePrediction o(id, core::ObstacleType::car, 4.5, 1.8, 1, 1, steps);
  o.set_weight(0, 0, 1.0);
  for (int t = 0; t < steps; ++t) {
    o.at(0, 0, t).mean = p;
    o.at(0, 0, t).cov = var * core::Mat2::Identity();
  }
  return o;
}

/// `count` obstacles around the straight lane, 2 members x 2 modes, moving with random velocities
/// and random SPD covariances.
inline core::PredictionSet random_predictions(std::mt19937& rng, int count, int steps, double dt = 0.1) {
  std::uniform_real_distribution<double> ux(5.0, 45.0), uy(-4.0, 4.0), uv(-6.0, 6.0), us(0.1, 1.0), ur(-0.3, 0.3),
      uw(0.2, 0.8);
  core::PredictionSet ps;
  ps.dt_s = dt;
  for (int i = 0; i < count; ++i) {
    core::ObstaclePrediction o(i, core::ObstacleType::car, 4.5, 1.8, 2, 2, steps);
    o.set_initial_speed(std::abs(uv(rng)));
    for (int m = 0; m < 2; ++m) {
      const double w = uw(rng);
      o.set_weight(m, 0, w);
      o.set_weight(m, 1, 1.0 - w);
      for (int k = 0; k < 2; ++k) {
        const core::Vec2 p0(ux(rng), uy(rng));
        const core::Vec2 vel(uv(rng), 0.3 * uv(rng));
        const double sx = us(rng), sy = us(rng), rho = ur(rng);
        for (int t = 0; t < steps; ++t) {
          const double grow = 1.0 + 0.05 * t;
          o.at(m, k, t).mean = p0 + (t + 1) * dt * vel;
          core::Mat2 c;
          c << sx * sx * grow, rho * sx * sy * grow, rho * sx * sy * grow, sy * sy * grow;
          o.at(m, k, t).cov = c;
        }
      }
    }
    ps.obstacles.push_back(o);
  }
  return ps;
}

inline core::PlanningContext context(const core::ReferencePath& ref, const core::PredictionSet* preds, double v0,
                                     double y0 = 0.0) {
  core::PlanningContext ctx;
  ctx.ego.x = 0.0;
  ctx.ego.y = y0;
  ctx.ego.v = v0;
  ctx.vehicle = core::commonroad_vehicle(2);
  ctx.reference = &ref;
  ctx.predictions = preds;
  return ctx;
}

}  // namespace uap::refiner::test
