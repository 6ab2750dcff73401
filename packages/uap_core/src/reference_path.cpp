// ReferencePath: resampling and smoothing of the route's centre line, and the Frenet conversions.
//
// Interpolation between the resampled nodes is cubic Hermite, for the position (node tangents from
// the node headings, of the segment's arc length) and for the heading (node slopes = node curvatures), so that the heading is
// C1, the curvature kappa(s) = dtheta/ds is continuous and position'(s) follows the heading closely.
// A point's projection solves (p - P(s)) . T(theta(s)) = 0 by Newton's method on that same frame,
// so to_cartesian(to_frenet(p)) == p up to rounding, whatever the curvature.
#include "uap_core/reference_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>

namespace uap::core {

struct ReferencePath::Frame {
  Vec2 p;
  Vec2 t;  // (cos theta, sin theta)
  double theta;
  double kappa;
  double dkappa;
};

namespace {

constexpr double kDomainTol = 1e-6;   // [m] how far before the start / after the end still projects
constexpr double kFoldMargin = 1e-6;  // 1 - kappa d must stay above this
constexpr int kLocalWindow = 1;       // segments either side of the hint (the descent below widens it)

/// (cos, sin) of base + delta from the cached (cos, sin) of base: a short Taylor series for the
/// small in-segment turn (error < 1e-14 for |delta| <= 0.25), the library otherwise. Every
/// conversion goes through this one function, so forward and inverse maps use identical frames.
Vec2 rotate_tangent(const Vec2& base, double delta) {
  double c = 0.0;
  double sn = 0.0;
  if (std::abs(delta) <= 0.25) {
    const double d2 = delta * delta;
    sn = delta * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0 * (1.0 - d2 / 72.0 * (1.0 - d2 / 110.0)))));
    c = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0 * (1.0 - d2 / 56.0 * (1.0 - d2 / 90.0 * (1.0 - d2 / 132.0)))));
  } else {
    c = std::cos(delta);
    sn = std::sin(delta);
  }
  return {base.x() * c - base.y() * sn, base.y() * c + base.x() * sn};
}

std::string point_text(const Vec2& p) {
  std::ostringstream os;
  os.precision(10);
  os << "(" << p.x() << ", " << p.y() << ")";
  return os.str();
}

}  // namespace

ReferencePath::ReferencePath(const std::vector<Vec2>& polyline, ReferencePathOptions options) {
  if (!(options.resample_step_m > 0.0) || !std::isfinite(options.resample_step_m)) {
    throw std::invalid_argument("ReferencePath: resample_step_m must be a positive number, got " +
                                std::to_string(options.resample_step_m));
  }
  if (options.smoothing_passes < 0) {
    throw std::invalid_argument("ReferencePath: smoothing_passes must be >= 0, got " +
                                std::to_string(options.smoothing_passes));
  }
  std::vector<Vec2> in;
  in.reserve(polyline.size());
  for (std::size_t i = 0; i < polyline.size(); ++i) {
    const Vec2& p = polyline[i];
    if (!p.allFinite()) {
      throw std::invalid_argument("ReferencePath: polyline point " + std::to_string(i) + " is not finite");
    }
    if (in.empty() || (p - in.back()).norm() > 1e-9) in.push_back(p);
  }
  if (in.size() < 2) {
    throw std::invalid_argument("ReferencePath: the polyline needs at least 2 distinct points, got " +
                                std::to_string(in.size()));
  }

  // Resample at (about) the step, by arc length along the input polyline.
  std::vector<double> cum(in.size(), 0.0);
  for (std::size_t i = 1; i < in.size(); ++i) cum[i] = cum[i - 1] + (in[i] - in[i - 1]).norm();
  const double total = cum.back();
  const auto n = static_cast<std::size_t>(std::max(2.0, std::round(total / options.resample_step_m) + 1.0));
  const double step = total / static_cast<double>(n - 1);
  std::vector<Vec2> pts(n);
  std::size_t seg = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double sk = (k + 1 == n) ? total : step * static_cast<double>(k);
    while (seg + 2 < in.size() && cum[seg + 1] < sk) ++seg;
    const double len = cum[seg + 1] - cum[seg];
    const double u = std::clamp((sk - cum[seg]) / len, 0.0, 1.0);
    pts[k] = in[seg] + u * (in[seg + 1] - in[seg]);
  }

  // Moving-average passes over the interior points; the endpoints stay where the route starts/ends.
  std::vector<Vec2> tmp(n);
  for (int pass = 0; pass < options.smoothing_passes && n > 2; ++pass) {
    tmp = pts;
    for (std::size_t i = 1; i + 1 < n; ++i) pts[i] = (tmp[i - 1] + tmp[i] + tmp[i + 1]) / 3.0;
  }
  pts_.clear();
  for (const Vec2& p : pts) {
    if (pts_.empty() || (p - pts_.back()).norm() > 1e-6) pts_.push_back(p);
  }
  if (pts_.size() < 2) pts_.push_back(pts.back());  // cannot happen for distinct endpoints; stay safe
  const std::size_t m = pts_.size();

  s_.assign(m, 0.0);
  for (std::size_t i = 1; i < m; ++i) s_[i] = s_[i - 1] + (pts_[i] - pts_[i - 1]).norm();

  // Node headings from central differences (exact tangents for evenly spaced points on a circle),
  // unwrapped so that interpolation never crosses the +-pi seam.
  theta_.assign(m, 0.0);
  auto dir = [&](std::size_t a, std::size_t b) {
    const Vec2 d = pts_[b] - pts_[a];
    return std::atan2(d.y(), d.x());
  };
  auto unwrap_near = [](double a, double ref) { return ref + wrap_angle(a - ref); };
  if (m == 2) {
    theta_[0] = theta_[1] = dir(0, 1);
  } else {
    theta_[1] = dir(0, 2);
    for (std::size_t i = 2; i + 1 < m; ++i) theta_[i] = unwrap_near(dir(i - 1, i + 1), theta_[i - 1]);
    // Ends: the chord direction is the tangent at the chord's midpoint; extrapolate to the node.
    theta_[0] = 2.0 * unwrap_near(dir(0, 1), theta_[1]) - theta_[1];
    theta_[m - 1] = 2.0 * unwrap_near(dir(m - 2, m - 1), theta_[m - 2]) - theta_[m - 2];
  }
  // Segment lengths: the arc through both nodes with their headings is longer than the chord by
  // (phi/2)/sin(phi/2). Using it as the Hermite tangent length and the s step keeps the curve's
  // speed |dP/ds| within O(phi^4) of 1, so s is its arc length and s-derivatives are geometric.
  for (std::size_t i = 1; i < m; ++i) {
    const double half = 0.5 * std::abs(theta_[i] - theta_[i - 1]);
    const double stretch = half < 1e-4 ? 1.0 + half * half / 6.0 : half / std::sin(half);
    s_[i] = s_[i - 1] + (pts_[i] - pts_[i - 1]).norm() * stretch;
  }
  kappa_.assign(m, 0.0);
  dkappa_.assign(m, 0.0);
  if (m > 2) {
    for (std::size_t i = 1; i + 1 < m; ++i) kappa_[i] = (theta_[i + 1] - theta_[i - 1]) / (s_[i + 1] - s_[i - 1]);
    kappa_[0] = kappa_[1];
    kappa_[m - 1] = kappa_[m - 2];
    for (std::size_t i = 1; i + 1 < m; ++i) dkappa_[i] = (kappa_[i + 1] - kappa_[i - 1]) / (s_[i + 1] - s_[i - 1]);
    dkappa_[0] = dkappa_[1];
    dkappa_[m - 1] = dkappa_[m - 2];
  }
  tangents_.resize(m);
  for (std::size_t i = 0; i < m; ++i) tangents_[i] = Vec2(std::cos(theta_[i]), std::sin(theta_[i]));
}

std::size_t ReferencePath::segment_of(double s) const {
  const auto it = std::upper_bound(s_.begin(), s_.end(), s);
  const auto i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, (it - s_.begin()) - 1));
  return std::min(i, s_.size() - 2);
}

ReferencePath::Frame ReferencePath::frame(std::size_t i, double s) const {
  const double h = s_[i + 1] - s_[i];
  const double u = (s - s_[i]) / h;
  const double u2 = u * u;
  const double u3 = u2 * u;
  const double h00 = 2.0 * u3 - 3.0 * u2 + 1.0;
  const double h10 = u3 - 2.0 * u2 + u;
  const double h01 = -2.0 * u3 + 3.0 * u2;
  const double h11 = u3 - u2;
  const double d00 = 6.0 * u2 - 6.0 * u;
  const double d10 = 3.0 * u2 - 4.0 * u + 1.0;
  const double d11 = 3.0 * u2 - 2.0 * u;
  Frame f;
  f.p = h00 * pts_[i] + (h10 * h) * tangents_[i] + h01 * pts_[i + 1] + (h11 * h) * tangents_[i + 1];
  f.theta = h00 * theta_[i] + h10 * h * kappa_[i] + h01 * theta_[i + 1] + h11 * h * kappa_[i + 1];
  f.kappa = (d00 * (theta_[i] - theta_[i + 1])) / h + d10 * kappa_[i] + d11 * kappa_[i + 1];
  f.t = rotate_tangent(tangents_[i], f.theta - theta_[i]);
  f.dkappa = dkappa_[i] + u * (dkappa_[i + 1] - dkappa_[i]);
  return f;
}

ReferencePath::Frame ReferencePath::frame_checked(double s, const char* what) const {
  if (s_.size() < 2) throw FrenetDomainError(std::string(what) + ": the reference path is empty");
  if (!std::isfinite(s) || s < -kDomainTol || s > length() + kDomainTol) {
    std::ostringstream os;
    os << what << ": s = " << s << " is outside the reference path [0, " << length() << "]";
    throw FrenetDomainError(os.str());
  }
  const double sc = std::clamp(s, 0.0, length());
  return frame(segment_of(sc), sc);
}

double ReferencePath::chord_distance2(std::size_t i, const Vec2& p, double* s_on) const {
  const Vec2 e = pts_[i + 1] - pts_[i];
  const double t = std::clamp((p - pts_[i]).dot(e) / e.squaredNorm(), 0.0, 1.0);
  *s_on = s_[i] + t * (s_[i + 1] - s_[i]);
  return (pts_[i] + t * e - p).squaredNorm();
}

Vec2 ReferencePath::position(double s) const { return frame_checked(std::clamp(s, 0.0, length()), "position").p; }
double ReferencePath::heading(double s) const {
  return wrap_angle(frame_checked(std::clamp(s, 0.0, length()), "heading").theta);
}
double ReferencePath::curvature(double s) const {
  return frame_checked(std::clamp(s, 0.0, length()), "curvature").kappa;
}
double ReferencePath::curvature_derivative(double s) const {
  return frame_checked(std::clamp(s, 0.0, length()), "curvature_derivative").dkappa;
}

FrenetPoint ReferencePath::to_frenet(const Vec2& p, double hint_s) const {
  if (s_.size() < 2) throw FrenetDomainError("to_frenet: the reference path is empty");
  if (!p.allFinite()) throw FrenetDomainError("to_frenet: the point " + point_text(p) + " is not finite");
  const std::size_t nseg = s_.size() - 1;

  // 1. The nearest chord: around the hint (local), else around the nearest node (global).
  std::size_t lo = 0;
  std::size_t hi = 0;
  if (hint_s >= 0.0 && std::isfinite(hint_s)) {
    const std::size_t i0 = segment_of(std::min(hint_s, length()));
    lo = i0 > static_cast<std::size_t>(kLocalWindow) ? i0 - kLocalWindow : 0;
    hi = std::min(nseg - 1, i0 + kLocalWindow);
  } else {
    std::size_t k = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < pts_.size(); ++j) {
      const double d2 = (pts_[j] - p).squaredNorm();
      if (d2 < best) {
        best = d2;
        k = j;
      }
    }
    lo = k > 0 ? k - 1 : 0;
    hi = std::min(nseg - 1, k);
  }
  std::size_t best_i = lo;
  double best_s = 0.0;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (std::size_t j = lo; j <= hi; ++j) {
    double sj = 0.0;
    const double d2 = chord_distance2(j, p, &sj);
    if (d2 < best_d2) {
      best_d2 = d2;
      best_i = j;
      best_s = sj;
    }
  }
  // The window expands by descent while the minimum sits at its edge.
  for (bool moved = true; moved;) {
    moved = false;
    double sj = 0.0;
    if (best_i > 0) {
      const double d2 = chord_distance2(best_i - 1, p, &sj);
      if (d2 < best_d2) {
        best_d2 = d2;
        best_s = sj;
        --best_i;
        moved = true;
        continue;
      }
    }
    if (best_i + 1 < nseg) {
      const double d2 = chord_distance2(best_i + 1, p, &sj);
      if (d2 < best_d2) {
        best_d2 = d2;
        best_s = sj;
        ++best_i;
        moved = true;
      }
    }
  }

  // 2. Newton on f(s) = (p - P(s)) . T(theta(s)), f'(s) = -(1 - kappa d).
  double s = best_s;
  std::size_t i = best_i;
  Frame f = frame(i, s);
  double d = 0.0;
  const double L = length();
  for (int iter = 0; iter < 30; ++iter) {
    const double c = f.t.x();
    const double sn = f.t.y();
    const Vec2 r = p - f.p;
    const double along = r.x() * c + r.y() * sn;
    d = -r.x() * sn + r.y() * c;
    const double denom = 1.0 - f.kappa * d;
    double s_new = s + (denom > 0.1 ? along / denom : along);
    if (s_new < 0.0) {
      if (s <= 0.0) {
        if (along < -kDomainTol) {
          std::ostringstream os;
          os << "to_frenet: the point " << point_text(p) << " projects " << -along
             << " m before the start of the reference path (s range [0, " << L << "], d = " << d << ")";
          throw FrenetDomainError(os.str());
        }
        break;
      }
      s_new = 0.0;
    } else if (s_new > L) {
      if (s >= L) {
        if (along > kDomainTol) {
          std::ostringstream os;
          os << "to_frenet: the point " << point_text(p) << " projects " << along
             << " m past the end of the reference path (s range [0, " << L << "], d = " << d << ")";
          throw FrenetDomainError(os.str());
        }
        break;
      }
      s_new = L;
    }
    // Newton converges quadratically (f' = -(1 - kappa d) holds to ~1e-8 relative, as kappa is
    // dtheta/ds of the frame): after a step below 1e-7 m the error is below 1e-13 m.
    const bool done = std::abs(s_new - s) < 1e-7;
    s = s_new;
    while (i > 0 && s < s_[i]) --i;
    while (i + 1 < nseg && s > s_[i + 1]) ++i;
    f = frame(i, s);
    if (done) break;
  }
  const Vec2 r = p - f.p;
  d = -r.x() * f.t.y() + r.y() * f.t.x();
  if (1.0 - f.kappa * d <= kFoldMargin) {
    std::ostringstream os;
    os << "to_frenet: the point " << point_text(p) << " lies beyond the centre of curvature (d = " << d
       << ", kappa = " << f.kappa << " at s = " << s << ", s range [0, " << L << "]): the frame folds";
    throw FrenetDomainError(os.str());
  }
  return {s, d};
}

Vec2 ReferencePath::to_cartesian(const FrenetPoint& fp) const {
  const Frame f = frame_checked(fp.s, "to_cartesian");
  if (1.0 - f.kappa * fp.d <= kFoldMargin) {
    std::ostringstream os;
    os << "to_cartesian: d = " << fp.d << " at s = " << fp.s << " lies beyond the centre of curvature (kappa = "
       << f.kappa << "): the frame folds";
    throw FrenetDomainError(os.str());
  }
  return f.p + fp.d * Vec2(-f.t.y(), f.t.x());
}

FrenetState ReferencePath::to_frenet(const State& st, double hint_s) const {
  const FrenetPoint fp = to_frenet(Vec2(st.x, st.y), hint_s);
  const Frame f = frame(segment_of(fp.s), fp.s);
  const double one_minus_kd = 1.0 - f.kappa * fp.d;
  const double dtheta = wrap_angle(st.yaw - f.theta);
  const double cos_dt = std::cos(dtheta);
  if (std::abs(cos_dt) < 1e-6) {
    std::ostringstream os;
    os << "to_frenet: the state at " << point_text(Vec2(st.x, st.y)) << " heads perpendicular to the reference path"
       << " (s = " << fp.s << ", d = " << fp.d << "): d' is unbounded";
    throw FrenetDomainError(os.str());
  }
  const double tan_dt = std::tan(dtheta);
  FrenetState out;
  out.s = fp.s;
  out.d = fp.d;
  out.d_prime = one_minus_kd * tan_dt;
  const double kr_d_prime = f.dkappa * fp.d + f.kappa * out.d_prime;
  out.d_pprime = -kr_d_prime * tan_dt +
                 one_minus_kd / (cos_dt * cos_dt) * (st.curvature * one_minus_kd / cos_dt - f.kappa);
  out.s_dot = st.v * cos_dt / one_minus_kd;
  const double dtheta_prime = one_minus_kd / cos_dt * st.curvature - f.kappa;
  out.s_ddot = (st.a * cos_dt - out.s_dot * out.s_dot * (out.d_prime * dtheta_prime - kr_d_prime)) / one_minus_kd;
  return out;
}

State ReferencePath::to_cartesian(const FrenetState& fs, double t_s) const {
  const Vec2 xy = to_cartesian(FrenetPoint{fs.s, fs.d});
  const Frame f = frame_checked(fs.s, "to_cartesian");
  const double one_minus_kd = 1.0 - f.kappa * fs.d;
  const double dtheta = std::atan2(fs.d_prime, one_minus_kd);
  const double cos_dt = std::cos(dtheta);
  const double tan_dt = fs.d_prime / one_minus_kd;
  const double kr_d_prime = f.dkappa * fs.d + f.kappa * fs.d_prime;
  State out;
  out.t_s = t_s;
  out.x = xy.x();
  out.y = xy.y();
  out.yaw = wrap_angle(dtheta + f.theta);
  out.curvature =
      (((fs.d_pprime + kr_d_prime * tan_dt) * cos_dt * cos_dt) / one_minus_kd + f.kappa) * cos_dt / one_minus_kd;
  // Negative s' is driving backwards along the path with the heading kept along it.
  const double speed = std::hypot(one_minus_kd * fs.s_dot, fs.s_dot * fs.d_prime);
  out.v = fs.s_dot < 0.0 ? -speed : speed;
  const double dtheta_prime = one_minus_kd / cos_dt * out.curvature - f.kappa;
  out.a = fs.s_ddot * one_minus_kd / cos_dt +
          fs.s_dot * fs.s_dot / cos_dt * (fs.d_prime * dtheta_prime - kr_d_prime);
  return out;
}

}  // namespace uap::core
