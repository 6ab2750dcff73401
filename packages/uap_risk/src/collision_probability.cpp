// Exact rectangle masses of rotated Gaussians and the paper's three-by-three collision probability.
#include "uap_risk/collision_probability.hpp"

#include "uap_risk/bivariate_normal.hpp"

#include "collision_bound.hpp"
#include "plackett_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uap::risk {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeadDistance2 = 1e300;  // tail mass exactly 0

/// The covariance rotated into a frame of heading (c, s): standard deviations and correlation.
struct FrameCovariance {
  double s1 = 0.0;
  double s2 = 0.0;
  double rho = 0.0;
};

/// The covariance (sxx, sxy, syy) in a frame of heading (c, s): its entries, not floored.
struct RotatedCovariance {
  double s11, s22, s12;
};

RotatedCovariance rotated_covariance(double c, double s, double sxx, double sxy, double syy) {
  const double cs = c * s;
  return {c * c * sxx + 2.0 * cs * sxy + s * s * syy, s * s * sxx - 2.0 * cs * sxy + c * c * syy,
          cs * (syy - sxx) + (c * c - s * s) * sxy};
}

FrameCovariance rotate_covariance(double c, double s, double sxx, double sxy, double syy, double floor_m) {
  const RotatedCovariance r = rotated_covariance(c, s, sxx, sxy, syy);
  const double floor2 = floor_m * floor_m;
  FrameCovariance f;
  f.s1 = std::sqrt(std::max(r.s11, floor2));
  f.s2 = std::sqrt(std::max(r.s22, floor2));
  f.rho = std::clamp(r.s12 / (f.s1 * f.s2), -1.0, 1.0);
  return f;
}

/// An obstacle Gaussian in the ego frame: its centre mean (u1, u2) and front offset (f1, f2).
struct EgoFrameGaussian {
  double u1, u2, f1, f2;
};

EgoFrameGaussian in_ego_frame(const EgoBox& ego, const ObstacleGaussian& g) {
  const double c = ego.c;
  const double s = ego.s;
  const double dx = g.mx - ego.cx;
  const double dy = g.my - ego.cy;
  return {c * dx + s * dy, -s * dx + c * dy, c * g.fx + s * g.fy, -s * g.fx + c * g.fy};
}

/// Standardised bound, clipped to +-infinity beyond the tail clip.
double clip(double z, double tail) {
  if (z > tail) return kInf;
  if (z < -tail) return -kInf;
  return z;
}

/// Standardised rectangle [u1 +- hl] x [u2 +- hw] around a mean at (u1, u2) in the rectangle frame;
/// false when it lies entirely beyond the tail clip.
struct Bounds {
  double a1, b1, a2, b2;
};

bool standardise(double u1, double u2, double hl, double hw, const FrameCovariance& f, Bounds& out,
                 double tail = kTailClipSigma) {
  const double a1 = (-hl - u1) / f.s1;
  const double b1 = (hl - u1) / f.s1;
  const double a2 = (-hw - u2) / f.s2;
  const double b2 = (hw - u2) / f.s2;
  if (a1 >= tail || b1 <= -tail || a2 >= tail || b2 <= -tail) return false;
  out = {clip(a1, tail), clip(b1, tail), clip(a2, tail), clip(b2, tail)};
  return true;
}

}  // namespace

double rectangle_probability(const Vec2& mean, const Mat2& cov, const OrientedBox& rect, double sigma_floor_m) {
  const double c = std::cos(rect.yaw);
  const double s = std::sin(rect.yaw);
  const FrameCovariance f = rotate_covariance(c, s, cov(0, 0), 0.5 * (cov(0, 1) + cov(1, 0)), cov(1, 1), sigma_floor_m);
  const Vec2 d = mean - rect.center;
  const double u1 = c * d.x() + s * d.y();
  const double u2 = -s * d.x() + c * d.y();
  Bounds b{};
  if (!standardise(u1, u2, rect.length / 2.0, rect.width / 2.0, f, b)) return 0.0;
  return CorrelatedNormal(f.rho).rectangle(b.a1, b.b1, b.a2, b.b2);
}

std::array<OrientedBox, 3> split_footprint(const OrientedBox& footprint) {
  const Vec2 step = footprint.heading() * (footprint.length / 3.0);
  std::array<OrientedBox, 3> parts;
  for (int i = 0; i < 3; ++i) {
    OrientedBox& p = parts[static_cast<std::size_t>(i)];
    p.center = footprint.center + static_cast<double>(i - 1) * step;
    p.yaw = footprint.yaw;
    p.length = footprint.length / 3.0;
    p.width = footprint.width;
  }
  return parts;
}

std::array<Vec2, 3> obstacle_centers(const Vec2& center, double yaw, double length_m) {
  const Vec2 half(std::cos(yaw) * length_m / 2.0, std::sin(yaw) * length_m / 2.0);
  return {center - half, center, center + half};
}

std::array<std::array<double, 3>, 3> rectangle_masses(const OrientedBox& ego_footprint, const Vec2& obstacle_center,
                                                      double obstacle_yaw, double obstacle_length_m, const Mat2& cov,
                                                      double sigma_floor_m) {
  const auto rects = split_footprint(ego_footprint);
  const auto means = obstacle_centers(obstacle_center, obstacle_yaw, obstacle_length_m);
  std::array<std::array<double, 3>, 3> m{};
  for (std::size_t r = 0; r < 3; ++r) {
    for (std::size_t g = 0; g < 3; ++g) m[r][g] = rectangle_probability(means[g], cov, rects[r], sigma_floor_m);
  }
  return m;
}

double collision_probability_reference(const OrientedBox& ego_footprint, const Vec2& obstacle_center,
                                       double obstacle_yaw, double obstacle_length_m, const Mat2& cov,
                                       double sigma_floor_m) {
  const auto m = rectangle_masses(ego_footprint, obstacle_center, obstacle_yaw, obstacle_length_m, cov, sigma_floor_m);
  double p = 0.0;
  for (std::size_t r = 0; r < 3; ++r) p += (m[r][0] + m[r][1] + m[r][2]) / 3.0;
  return p;
}

ObstacleGaussian ObstacleGaussian::from(const Vec2& center, double yaw, double length_m, const Mat2& cov) {
  return {center.x(), center.y(), std::cos(yaw) * length_m / 2.0, std::sin(yaw) * length_m / 2.0,
          cov(0, 0), 0.5 * (cov(0, 1) + cov(1, 0)), cov(1, 1)};
}

namespace detail {

int bound_arguments(const EgoBox& ego, const ObstacleGaussian& g, double sigma_floor_m, double tail_sigma,
                    double* z) {
  // The covariance in the ego frame, floored and clamped as rotate_covariance() does (its
  // standard deviations and correlation), without square roots.
  const RotatedCovariance r = rotated_covariance(ego.c, ego.s, g.sxx, g.sxy, g.syy);
  const double floor2 = sigma_floor_m * sigma_floor_m;
  const double v11 = std::max(r.s11, floor2);
  const double v22 = std::max(r.s22, floor2);
  double v12 = r.s12;
  if (v12 * v12 > v11 * v22) v12 = std::copysign(std::sqrt(v11 * v22), v12);
  const auto [u1, u2, f1, f2] = in_ego_frame(ego, g);
  // The precision matrix of the floored covariance is [[v22, -v12], [-v12, v11]] / det; one
  // division gives 1/v11, 1/v22 and 1/det. A (near-)singular covariance (|rho| ~ 1 after the
  // clamp) keeps only the axis distances, which stay valid bounds.
  const double det = v11 * v22 - v12 * v12;
  const bool regular = det > 1e-9 * v11 * v22;
  const double inv = 1.0 / (v11 * v22 * (regular ? det : 1.0));
  const double inv_det = regular ? v11 * v22 * inv : 0.0;
  const double i11 = v22 * (regular ? det : 1.0) * inv;
  const double i22 = v11 * (regular ? det : 1.0) * inv;
  const double r12 = v12 * i11;  // regression slopes of x2 on x1 and of x1 on x2
  const double r21 = v12 * i22;
  const double tail2 = tail_sigma * tail_sigma;
  const double hl = ego.half_length;
  const double hw = ego.half_width;
  int live = 0;
  for (int j = -1; j <= 1; ++j) {
    const double w1 = u1 + j * f1;  // the mean relative to the rectangle centre
    const double w2 = u2 + j * f2;
    // Distances of the mean from the rectangle along its axes (0 inside the slab).
    const double e1 = std::max(0.0, std::abs(w1) - hl);
    const double e2 = std::max(0.0, std::abs(w2) - hw);
    // The same tail clip as collision_probability()'s standardise(): the rectangle is dropped when
    // it lies beyond tail_sigma along an axis.
    const double z1 = e1 * e1 * i11;
    const double z2 = e2 * e2 * i22;
    const bool dead = z1 >= tail2 || z2 >= tail2;  // branch-free: a dead one gets tail mass 0
    // Squared Mahalanobis distance of the mean from the rectangle (branch-free): the nearest point
    // lies on a face that faces the mean; on face x1 = +-hl the best x2 is the unconstrained
    // optimum (giving e1^2 / v11) clamped to the face, and likewise on x2 = +-hw. A face the mean
    // is not outside of does not count (its term is replaced by +inf).
    const double d1 = std::copysign(e1, w1);  // mean minus face, along axis 1
    const double dd2 = w2 - std::clamp(w2 - r12 * d1, -hw, hw);
    const double face1 = (v22 * d1 * d1 - 2.0 * v12 * d1 * dd2 + v11 * dd2 * dd2) * inv_det;
    const double d2f = std::copysign(e2, w2);
    const double dd1 = w1 - std::clamp(w1 - r21 * d2f, -hl, hl);
    const double face2 = (v22 * dd1 * dd1 - 2.0 * v12 * dd1 * d2f + v11 * d2f * d2f) * inv_det;
    const double m2 = std::min(e1 > 0.0 ? face1 : 1e300, e2 > 0.0 ? face2 : 1e300);
    // The half-plane tangent to the Mahalanobis ball at the nearest point holds the rectangle
    // (convex), and its mass is Phi(-sqrt(m2)); the axis distances stay as a floor (rounding, and
    // the singular case).
    const double d2 = std::max(std::max(z1, z2), m2 < 1e300 ? m2 : 0.0);
    // Phi(-d) bounds the mass only for a mean outside the rectangle; inside, the bound is 1.
    z[j + 1] = dead ? kDeadDistance2 : d2 > 0.0 ? d2 : -1.0;
    live += dead ? 0 : 1;
  }
  return live;
}

}  // namespace detail

double collision_probability_bound(const EgoBox& ego, const ObstacleGaussian& g, double sigma_floor_m,
                                   double tail_sigma) {
  double z[3];
  if (detail::bound_arguments(ego, g, sigma_floor_m, tail_sigma, z) == 0) return 0.0;
  double phi[3];
  detail::tail_mass_batch(z, 3, phi);
  const double p = phi[0] + phi[1] + phi[2];
  return detail::bound_from_masses(p);
}

double collision_probability(const EgoBox& ego, const ObstacleGaussian& g, double sigma_floor_m, double tail_sigma) {
  const FrameCovariance f = rotate_covariance(ego.c, ego.s, g.sxx, g.sxy, g.syy, sigma_floor_m);
  const auto [u1, u2, f1, f2] = in_ego_frame(ego, g);
  std::array<Bounds, 3> bounds{};
  int live = 0;
  for (int j = -1; j <= 1; ++j) {
    Bounds b{};
    if (standardise(u1 + j * f1, u2 + j * f2, ego.half_length, ego.half_width, f, b, tail_sigma)) {
      bounds[static_cast<std::size_t>(live++)] = b;
    }
  }
  if (live == 0) return 0.0;
  const CorrelatedNormal normal(f.rho);
  double p = 0.0;
  if (normal.plackett()) {
    // All corners of the live rectangles through one batched quadrature and all marginal bounds
    // through one batched Phi; per rectangle the product of the marginals plus the four
    // correlation terms (as CorrelatedNormal::rectangle). A marginal P(a < Z < b) is taken as
    // Phi(b) - Phi(a) or, when a >= 0, Phi(-a) - Phi(-b), so a tail interval keeps its precision.
    double h[12];
    double k[12];
    double x[12] = {};
    double phi[12];
    for (int i = 0; i < live; ++i) {
      const Bounds& b = bounds[static_cast<std::size_t>(i)];
      h[4 * i] = b.a1;
      k[4 * i] = b.a2;
      h[4 * i + 1] = b.b1;
      k[4 * i + 1] = b.a2;
      h[4 * i + 2] = b.a1;
      k[4 * i + 2] = b.b2;
      h[4 * i + 3] = b.b1;
      k[4 * i + 3] = b.b2;
      const bool upper1 = b.a1 >= 0.0;
      const bool upper2 = b.a2 >= 0.0;
      x[4 * i] = upper1 ? -b.a1 : b.b1;
      x[4 * i + 1] = upper1 ? -b.b1 : b.a1;
      x[4 * i + 2] = upper2 ? -b.a2 : b.b2;
      x[4 * i + 3] = upper2 ? -b.b2 : b.a2;
    }
    detail::normal_cdf_batch(x, 4 * live, phi);
    double t[12];
    normal.plackett_terms(h, k, 4 * live, t);
    for (int i = 0; i < live; ++i) {
      const double m1 = std::max(0.0, phi[4 * i] - phi[4 * i + 1]);
      const double m2 = std::max(0.0, phi[4 * i + 2] - phi[4 * i + 3]);
      const double v = m1 * m2 + t[4 * i] - t[4 * i + 1] - t[4 * i + 2] + t[4 * i + 3];
      p += std::clamp(v, 0.0, std::min(m1, m2));
    }
    return p / 3.0;
  }
  for (int i = 0; i < live; ++i) {
    const Bounds& b = bounds[static_cast<std::size_t>(i)];
    p += normal.rectangle(b.a1, b.b1, b.a2, b.b2);
  }
  return p / 3.0;
}

}  // namespace uap::risk
