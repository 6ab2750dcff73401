// ReferencePath: the Frenet frame along a route's centre line, with point and full-state
// conversions between Cartesian (x, y, yaw, v, a, kappa) and Frenet (s, s', s'', d, d', d'').
#pragma once

#include "uap_core/geometry.hpp"

#include <stdexcept>
#include <vector>

namespace uap::core {

/// Thrown when a point or state cannot be expressed in the frame (outside the projection domain:
/// before the start or past the end of the path, or beyond |d| = 1/kappa where the frame folds).
class FrenetDomainError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct FrenetPoint {
  double s = 0.0;
  double d = 0.0;  ///< positive to the left of the path
};

/// Full Frenet state: time derivatives of s, and derivatives of d with respect to s.
struct FrenetState {
  double s = 0.0;
  double s_dot = 0.0;
  double s_ddot = 0.0;
  double d = 0.0;
  double d_prime = 0.0;   ///< dd/ds
  double d_pprime = 0.0;  ///< d^2d/ds^2
};

struct ReferencePathOptions {
  double resample_step_m = 0.5;  ///< spacing of the resampled path
  int smoothing_passes = 3;      ///< moving-average passes over the resampled interior points
};

class ReferencePath {
 public:
  ReferencePath() = default;
  /// Builds from a polyline (>= 2 distinct points): resampled at a fixed step, smoothed, then
  /// heading, curvature and its derivative computed along it. Throws std::invalid_argument.
  explicit ReferencePath(const std::vector<Vec2>& polyline, ReferencePathOptions options = {});

  [[nodiscard]] double length() const { return s_.empty() ? 0.0 : s_.back(); }
  [[nodiscard]] const std::vector<Vec2>& points() const { return pts_; }
  [[nodiscard]] const std::vector<double>& arc_lengths() const { return s_; }

  [[nodiscard]] Vec2 position(double s) const;
  [[nodiscard]] double heading(double s) const;
  [[nodiscard]] double curvature(double s) const;
  [[nodiscard]] double curvature_derivative(double s) const;  ///< dkappa/ds

  /// Projection of a point. `hint_s` >= 0 (e.g. last cycle's s) makes it a local search.
  /// Throws FrenetDomainError outside the projection domain.
  [[nodiscard]] FrenetPoint to_frenet(const Vec2& p, double hint_s = -1.0) const;
  [[nodiscard]] Vec2 to_cartesian(const FrenetPoint& f) const;

  [[nodiscard]] FrenetState to_frenet(const State& s, double hint_s = -1.0) const;
  /// Inverse of the state conversion; `t_s` is copied into the result.
  [[nodiscard]] State to_cartesian(const FrenetState& f, double t_s = 0.0) const;

 private:
  struct Frame;  // position, heading, curvature and its derivative at one arc length (see .cpp)
  [[nodiscard]] std::size_t segment_of(double s) const;
  [[nodiscard]] Frame frame(std::size_t segment, double s) const;
  [[nodiscard]] Frame frame_checked(double s, const char* what) const;
  [[nodiscard]] double chord_distance2(std::size_t segment, const Vec2& p, double* s_on) const;

  std::vector<Vec2> pts_;
  std::vector<double> s_;
  std::vector<double> theta_;   // unwrapped node headings (continuous along the path)
  std::vector<double> kappa_;
  std::vector<double> dkappa_;
  std::vector<Vec2> tangents_;  // (cos, sin) of theta_, cached for the hot path
};

}  // namespace uap::core
