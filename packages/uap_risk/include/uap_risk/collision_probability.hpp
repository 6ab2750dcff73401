// Collision probability of the ego footprint with one bivariate Gaussian of an obstacle (paper
// eq. 6 with its three-Gaussian / three-rectangle approximation), integrated exactly in the ego
// rectangles' own rotated frame with Genz's bivariate normal method.
#pragma once

#include "uap_core/collision.hpp"
#include "uap_core/geometry.hpp"

#include <array>

namespace uap::risk {

using core::Mat2;
using core::OrientedBox;
using core::Vec2;

/// Standardised bounds beyond this many sigmas are treated as infinite (tail mass < 1e-17).
inline constexpr double kTailClipSigma = 8.5;

/// Probability mass of `rect` under N(mean, cov): the Gaussian is rotated into the rectangle's
/// frame, standardised (each standard deviation floored at `sigma_floor_m` so a singular
/// covariance stays integrable) and the rectangle integrated by inclusion-exclusion.
[[nodiscard]] double rectangle_probability(const Vec2& mean, const Mat2& cov, const OrientedBox& rect,
                                           double sigma_floor_m = 1e-6);

/// The ego footprint split into three equal rectangles along its length: rear, middle, front.
[[nodiscard]] std::array<OrientedBox, 3> split_footprint(const OrientedBox& footprint);

/// The three Gaussian centres of an obstacle of length `length_m` whose centre is at `center`
/// heading `yaw`: rear, centre, front.
[[nodiscard]] std::array<Vec2, 3> obstacle_centers(const Vec2& center, double yaw, double length_m);

/// masses[r][g]: probability of ego rectangle r (rear, middle, front) under the obstacle Gaussian
/// g (rear, centre, front), all with covariance `cov`. The literal form of the paper's model.
[[nodiscard]] std::array<std::array<double, 3>, 3> rectangle_masses(const OrientedBox& ego_footprint,
                                                                    const Vec2& obstacle_center,
                                                                    double obstacle_yaw, double obstacle_length_m,
                                                                    const Mat2& cov, double sigma_floor_m = 1e-6);

/// P = sum over the three ego rectangles of the mean over the three obstacle Gaussians (the
/// reference implementation: nine rectangle integrals).
[[nodiscard]] double collision_probability_reference(const OrientedBox& ego_footprint, const Vec2& obstacle_center,
                                                     double obstacle_yaw, double obstacle_length_m, const Mat2& cov,
                                                     double sigma_floor_m = 1e-6);

/// The ego footprint in the form the hot path wants (centre, heading as cos/sin, half sizes): the
/// separating-axis test's box of uap_core (`EgoBox::of(box)`).
using EgoBox = core::BoxFrame;

/// One obstacle Gaussian in the hot path's form: centre mean, offset of the front centre from it
/// ((l/2)(cos yaw, sin yaw)) and the covariance entries.
struct ObstacleGaussian {
  double mx = 0.0;
  double my = 0.0;
  double fx = 0.0;
  double fy = 0.0;
  double sxx = 0.0;
  double sxy = 0.0;
  double syy = 0.0;

  [[nodiscard]] static ObstacleGaussian from(const Vec2& center, double yaw, double length_m, const Mat2& cov);
};

/// The same number as collision_probability_reference, fast: the three ego rectangles tile the
/// footprint, so the sum of their masses is the footprint's mass (their shared edges cancel in
/// inclusion-exclusion); one rotation of the covariance, one correlation set-up, and at most
/// three rectangle integrals. Standardised bounds beyond `tail_sigma` count as infinite (a
/// Gaussian whose rectangle lies beyond them contributes 0), so the result is exact to
/// 4 Phi(-tail_sigma) (1e-16 at the default kTailClipSigma, 4e-9 at 6).
[[nodiscard]] double collision_probability(const EgoBox& ego, const ObstacleGaussian& gaussian,
                                           double sigma_floor_m = 1e-6, double tail_sigma = kTailClipSigma);

/// A cheap upper bound of collision_probability() with the same arguments (one batched Phi of
/// three values, no bivariate integral): per obstacle Gaussian the rectangle lies inside a
/// half-plane, so its mass is at most the half-plane's, Phi(-d). d is the largest of three
/// standardised distances of the mean from the rectangle: along each rectangle axis, and along the
/// direction to the rectangle's nearest point (which makes the bound tight in the corner regions,
/// where the axis bounds are loose). Rectangles beyond `tail_sigma` along an axis give 0, as in
/// collision_probability(), so bound == 0 exactly when the probability is 0 by the tail clip; a
/// Gaussian whose mean lies inside the footprint counts 1. A relative margin of 1e-7 keeps the
/// floating-point result above collision_probability()'s wherever that is above its own accuracy
/// (~1e-13 absolute).
[[nodiscard]] double collision_probability_bound(const EgoBox& ego, const ObstacleGaussian& gaussian,
                                                 double sigma_floor_m = 1e-6, double tail_sigma = kTailClipSigma);

}  // namespace uap::risk
