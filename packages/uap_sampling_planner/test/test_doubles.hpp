// Test doubles for the planner's tests and benchmarks: a SAU-like Gaussian-bump risk over the
// prediction means and a box-overlap preliminary check (the real models live in uap_risk), plus
// small scene builders (straight roads, rectangle drivable areas, constant-position predictions).
#pragma once

#include "uap_core/occupancy.hpp"
#include "uap_core/prediction.hpp"
#include "uap_core/reference_path.hpp"
#include "uap_core/risk_model.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace uap::planning::testing {

/// Risk of a trajectory: per obstacle the maximum over time of a Gaussian bump
/// exp(-1/2 r^T (Sigma + s^2 I)^-1 r) around the predicted mean (r = ego centre - mean, s = ego
/// half-length), summed over obstacles (SAU-like: member 0, mode 0). The preliminary check fails
/// when the ego centre, in the obstacle's frame, lies within the sum of half-extents plus a margin.
class BumpRisk final : public core::RiskModel {
 public:
  explicit BumpRisk(double margin_m = 0.3) : margin_(margin_m) {}
  [[nodiscard]] std::string_view name() const override { return "test_bump"; }

  void prepare(const core::PredictionSet& p, const core::VehicleParameters& ego) override {
    const double s2 = 0.25 * ego.length_m * ego.length_m;
    obstacles_.resize(p.obstacles.size());
    for (std::size_t i = 0; i < p.obstacles.size(); ++i) {
      const auto& o = p.obstacles[i];
      auto& steps = obstacles_[i];
      steps.resize(static_cast<std::size_t>(o.steps()));
      for (int t = 0; t < o.steps(); ++t) {
        const auto& g = o.at(0, 0, t);
        steps[static_cast<std::size_t>(t)] = {g.mean, (g.cov + s2 * core::Mat2::Identity()).inverse()};
      }
    }
    prepared_ = true;
    ego_ = ego;
    predictions_ = p;
  }

  [[nodiscard]] double total(const core::Trajectory& tr) const override {
    if (!prepared_) throw std::logic_error("BumpRisk: not prepared");
    double sum = 0.0;
    for (const auto& steps : obstacles_) sum += obstacle_risk(tr, steps);
    return sum;
  }

  [[nodiscard]] core::RiskResult evaluate(const core::Trajectory& tr, const core::VehicleParameters& ego,
                                          const core::PredictionSet& p) const override {
    BumpRisk copy(margin_);
    copy.prepare(p, ego);
    core::RiskResult r;
    for (std::size_t i = 0; i < copy.obstacles_.size(); ++i) {
      core::ObstacleRisk o;
      o.obstacle_id = p.obstacles[i].obstacle_id();
      o.risk = obstacle_risk(tr, copy.obstacles_[i]);
      r.total += o.risk;
      r.per_obstacle.push_back(o);
    }
    return r;
  }

  [[nodiscard]] core::PreliminaryCheckResult preliminary_check(const core::Trajectory& tr,
                                                               const core::VehicleParameters& ego,
                                                               const core::PredictionSet& p) const override {
    ++checks_;
    for (const auto& o : p.obstacles) {
      const double hx = 0.5 * (o.length_m() + ego.length_m) + margin_;
      const double hy = 0.5 * (o.width_m() + ego.width_m) + margin_;
      const std::size_t n = std::min(tr.states.size() - 1, static_cast<std::size_t>(o.steps()));
      for (std::size_t k = 1; k <= n; ++k) {
        const int t = static_cast<int>(k) - 1;
        const core::Vec2 r = core::Vec2(tr.states[k].x, tr.states[k].y) - o.at(0, 0, t).mean;
        const double yaw = o.heading(0, 0, t);
        const double x = std::cos(yaw) * r.x() + std::sin(yaw) * r.y();
        const double y = -std::sin(yaw) * r.x() + std::cos(yaw) * r.y();
        if (std::abs(x) < hx && std::abs(y) < hy) return {false, 1.0, o.obstacle_id()};
      }
    }
    return {};
  }

  [[nodiscard]] core::PreliminaryCheckResult preliminary_check(const core::Trajectory& tr) const override {
    if (!prepared_) throw std::logic_error("BumpRisk: not prepared");
    return preliminary_check(tr, ego_, predictions_);
  }

  [[nodiscard]] long checks() const { return checks_; }

 private:
  struct Step {
    core::Vec2 mean;
    core::Mat2 info;
  };
  static double obstacle_risk(const core::Trajectory& tr, const std::vector<Step>& steps) {
    double worst = 0.0;
    const std::size_t n = std::min(tr.states.size() - 1, steps.size());
    for (std::size_t k = 1; k <= n; ++k) {
      const Step& s = steps[k - 1];
      const core::Vec2 r = core::Vec2(tr.states[k].x, tr.states[k].y) - s.mean;
      worst = std::max(worst, std::exp(-0.5 * r.dot(s.info * r)));
    }
    return worst;
  }
  double margin_;
  bool prepared_ = false;
  core::VehicleParameters ego_;
  core::PredictionSet predictions_;
  std::vector<std::vector<Step>> obstacles_;
  mutable long checks_ = 0;
};

struct ObstacleSpec {
  int id = 0;
  double x = 0.0, y = 0.0, yaw = 0.0, v = 0.0;  ///< constant velocity along yaw (0: static)
  double length = 4.5, width = 1.8;
};

/// Constant-velocity (or constant-position with v = 0) predictions, covariance diag(0.1, 0.1).
inline core::PredictionSet predictions(const std::vector<ObstacleSpec>& specs, double t0, int steps, double dt = 0.1) {
  core::PredictionSet p;
  p.t0_s = t0;
  p.dt_s = dt;
  for (const auto& s : specs) {
    core::ObstaclePrediction o(s.id, core::ObstacleType::car, s.length, s.width, 1, 1, steps);
    o.set_weight(0, 0, 1.0);
    o.set_initial_heading(s.yaw);
    o.set_initial_speed(s.v);
    for (int t = 0; t < steps; ++t) {
      const double tt = (t + 1) * dt;
      o.at(0, 0, t).mean = core::Vec2(s.x + s.v * tt * std::cos(s.yaw), s.y + s.v * tt * std::sin(s.yaw));
      o.at(0, 0, t).cov = core::default_deterministic_covariance();
    }
    p.obstacles.push_back(std::move(o));
  }
  return p;
}

/// Straight reference path along +x at y = 0 from x0 to x1.
inline core::ReferencePath straight_path(double x0 = -20.0, double x1 = 400.0) {
  return core::ReferencePath({core::Vec2(x0, 0.0), core::Vec2(x1, 0.0)});
}

/// Axis-aligned rectangle drivable area [x0, x1] x [y0, y1].
inline core::DrivableArea rectangle_area(double x0, double x1, double y0, double y1) {
  return core::DrivableArea({{core::Vec2(x0, y0), core::Vec2(x1, y0), core::Vec2(x1, y1), core::Vec2(x0, y1)}});
}

/// Circle of radius r around the origin, counter-clockwise from angle 0 to `sweep`.
inline core::ReferencePath circle_path(double r, double sweep, int points = 400) {
  std::vector<core::Vec2> pts;
  for (int i = 0; i <= points; ++i) {
    const double a = sweep * i / points;
    pts.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  return core::ReferencePath(pts, {0.25, 3});
}

}  // namespace uap::planning::testing
