// Genz's method for the bivariate normal upper probability (Genz 2004, "Numerical computation of
// rectangular bivariate and trivariate normal and t probabilities"): Gauss-Legendre quadrature of
// Plackett's integral in asin(rho) for |rho| < 0.925, and for |rho| >= 0.925 the
// Drezner-Wesolowsky form integrated in sqrt(1 - r^2) with its small-x Taylor part subtracted and
// integrated in closed form (20 points). Genz uses 6 / 12 / 20 Plackett points for |rho| < 0.3 /
// 0.75 / 0.925 (1e-15); the hot path needs fewer: the tiers below (4, 5, 6, 8, 10, 12, 16 points)
// keep every corner term within 5e-14 of the converged integral over |h|, |k| <= 8.5 (measured
// against a 200-point rule on a 0.1 grid), which roughly halves the exponentials per corner in the
// common low-correlation case.
#include "uap_risk/bivariate_normal.hpp"

#include "plackett_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace uap::risk {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kSqrt2Pi = 2.5066282746310002;  // sqrt(2 pi)
// Correlation terms whose exponent is below -36 contribute < 1e-16: skipped.
constexpr double kNegligibleExponent = 36.0;

/// The n-point Gauss-Legendre rule on [-1, 1], found by Newton's method on P_n.
template <int N>
struct GaussLegendre {
  std::array<double, N> x{};
  std::array<double, N> w{};
  GaussLegendre() {
    for (int i = 0; i < (N + 1) / 2; ++i) {
      double z = std::cos(kPi * (i + 0.75) / (N + 0.5));
      double dp = 0.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0;
        double p1 = z;
        for (int j = 2; j <= N; ++j) {
          const double p2 = ((2.0 * j - 1.0) * z * p1 - (j - 1.0) * p0) / j;
          p0 = p1;
          p1 = p2;
        }
        dp = N * (z * p1 - p0) / (z * z - 1.0);
        const double step = p1 / dp;
        z -= step;
        if (std::abs(step) < 1e-16) break;
      }
      const double weight = 2.0 / ((1.0 - z * z) * dp * dp);
      x[static_cast<std::size_t>(i)] = -z;
      x[static_cast<std::size_t>(N - 1 - i)] = z;
      w[static_cast<std::size_t>(i)] = weight;
      w[static_cast<std::size_t>(N - 1 - i)] = weight;
    }
    for (int i = 0; i < N; ++i) u[static_cast<std::size_t>(i)] = (x[static_cast<std::size_t>(i)] + 1.0) / 2.0;
  }
  std::array<double, N> u{};  // the nodes mapped to [0, 1]
};

const GaussLegendre<4> kGl4;
const GaussLegendre<5> kGl5;
const GaussLegendre<6> kGl6;
const GaussLegendre<8> kGl8;
const GaussLegendre<10> kGl10;
const GaussLegendre<12> kGl12;
const GaussLegendre<16> kGl16;
const GaussLegendre<20> kGl20;

/// Plackett node count for |rho| (see the file comment).
int plackett_node_count(double ar) {
  if (ar < 0.15) return 4;
  if (ar < 0.275) return 5;
  if (ar < 0.4) return 6;
  if (ar < 0.6) return 8;
  if (ar < 0.725) return 10;
  if (ar < 0.825) return 12;
  return 16;
}

/// sin(x) for |x| <= 1.2 (the Plackett angles lie in [0, asin(0.925)]): Taylor series to x^21.
inline double sin_small(double x) {
  const double x2 = x * x;
  double p = -1.0 / 51090942171709440000.0;
  p = p * x2 + 1.0 / 121645100408832000.0;
  p = p * x2 - 1.0 / 355687428096000.0;
  p = p * x2 + 1.0 / 1307674368000.0;
  p = p * x2 - 1.0 / 6227020800.0;
  p = p * x2 + 1.0 / 39916800.0;
  p = p * x2 - 1.0 / 362880.0;
  p = p * x2 + 1.0 / 5040.0;
  p = p * x2 - 1.0 / 120.0;
  p = p * x2 + 1.0 / 6.0;
  return x - x * x2 * p;
}

template <int N>
void copy_rule(const GaussLegendre<N>& rule, std::array<double, 20>& x, std::array<double, 20>& w) {
  for (int i = 0; i < N; ++i) {
    x[static_cast<std::size_t>(i)] = rule.x[static_cast<std::size_t>(i)];
    w[static_cast<std::size_t>(i)] = rule.w[static_cast<std::size_t>(i)];
  }
}

/// Plackett's nodes: exponent a_i h k - b_i (h^2 + k^2) / 2 with sin t_i = sin(asin(rho) u_i),
/// a_i = sin t_i / cos^2 t_i, b_i = 1 / cos^2 t_i. A fixed-length loop the compiler vectorises.
template <int N>
void plackett_nodes(const GaussLegendre<N>& rule, double asr, double* a, double* b, double* w) {
  for (int i = 0; i < N; ++i) {
    const double sn = sin_small(asr * rule.u[static_cast<std::size_t>(i)]);
    const double inv = 1.0 / ((1.0 - sn) * (1.0 + sn));
    a[i] = sn * inv;
    b[i] = inv;
    w[i] = rule.w[static_cast<std::size_t>(i)];
  }
}

}  // namespace

double normal_cdf(double x) { return 0.5 * std::erfc(-x * std::numbers::sqrt2 / 2.0); }

double normal_interval(double a, double b) {
  if (!(b > a)) return 0.0;
  // Subtract the two smaller tail masses so neither tail loses precision.
  if (a >= 0.0) return normal_cdf(-a) - normal_cdf(-b);
  return normal_cdf(b) - normal_cdf(a);
}

CorrelatedNormal::CorrelatedNormal(double rho) {
  rho_ = std::isnan(rho) ? 0.0 : std::clamp(rho, -1.0, 1.0);
  const double ar = std::abs(rho_);
  if (ar < 1e-14) {
    branch_ = Branch::independent;
    return;
  }
  if (ar >= 1.0 - 1e-14) {
    branch_ = Branch::degenerate;
    return;
  }
  if (ar < 0.925) {
    // Plackett: L = Phi(-h)Phi(-k) + 1/(2 pi) int_0^asin(rho) exp(-(h^2 + k^2 - 2hk sin t)/(2 cos^2 t)) dt
    branch_ = Branch::plackett;
    nodes_ = plackett_node_count(ar);
    const double asr = std::asin(rho_);
    scale_ = asr / (4.0 * kPi);
    double* a = a_.data();
    double* b = b_.data();
    double* w = w_.data();
    switch (nodes_) {
      case 4: plackett_nodes(kGl4, asr, a, b, w); break;
      case 5: plackett_nodes(kGl5, asr, a, b, w); break;
      case 6: plackett_nodes(kGl6, asr, a, b, w); break;
      case 8: plackett_nodes(kGl8, asr, a, b, w); break;
      case 10: plackett_nodes(kGl10, asr, a, b, w); break;
      case 12: plackett_nodes(kGl12, asr, a, b, w); break;
      default: plackett_nodes(kGl16, asr, a, b, w); break;
    }
    return;
  }
  nodes_ = 20;
  std::array<double, kMaxNodes> x;
  std::array<double, kMaxNodes> w;
  copy_rule(kGl20, x, w);
  // High correlation: integrate over s = sqrt(1 - r^2) in [0, sqrt(1 - rho^2)].
  branch_ = Branch::high;
  scale_ = std::sqrt((1.0 - ar) * (1.0 + ar));
  const double half = scale_ / 2.0;
  for (int i = 0; i < nodes_; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const double s = half * (x[u] + 1.0);
    const double xs = s * s;
    const double rs = std::sqrt((1.0 - s) * (1.0 + s));
    a_[u] = xs;
    b_[u] = rs;
    g_[u] = (1.0 - rs) / (2.0 * (1.0 + rs));
    w_[u] = half * w[u];
  }
}

void CorrelatedNormal::plackett_terms(const double* h, const double* k, int n, double* out) const {
  // Corners that are infinite or whose largest exponent is below -kNegligibleExponent get 0, as in
  // plackett_term(); the others are packed to the front so the batched kernel runs on as few
  // vectors as possible.
  double hk[detail::kMaxCorners];
  double hs[detail::kMaxCorners];
  int slot[detail::kMaxCorners];
  const double limit = kNegligibleExponent * (1.0 + std::abs(rho_));
  int live = 0;
  for (int q = 0; q < n; ++q) {
    out[q] = 0.0;
    if (!std::isfinite(h[q]) || !std::isfinite(k[q])) continue;
    const double s = (h[q] * h[q] + k[q] * k[q]) / 2.0;
    if (s > limit) continue;
    hk[live] = h[q] * k[q];
    hs[live] = s;
    slot[live++] = q;
  }
  if (live == 0) return;
  for (int q = live; q < detail::kMaxCorners; ++q) {
    hk[q] = 0.0;
    hs[q] = 1e4;  // exp(<= -1e4) is exactly 0
  }
  double sums[detail::kMaxCorners];
  detail::plackett_sums(a_.data(), b_.data(), w_.data(), nodes_, hk, hs, live, sums);
  for (int q = 0; q < live; ++q) out[slot[q]] = scale_ * sums[q];
}

double CorrelatedNormal::plackett_term(double h, double k) const {
  if (!std::isfinite(h) || !std::isfinite(k)) return 0.0;
  const double hk = h * k;
  const double hs = (h * h + k * k) / 2.0;
  if (hs > kNegligibleExponent * (1.0 + std::abs(rho_))) return 0.0;
  double sum = 0.0;
  for (int i = 0; i < nodes_; ++i) {
    const auto u = static_cast<std::size_t>(i);
    sum += w_[u] * std::exp(a_[u] * hk - b_[u] * hs);
  }
  return scale_ * sum;
}

// For rho in (0.925, 1): L = Phi(-max(h, k)) - (1/2pi) int_0^a exp(-bs/(2x^2) - hk/2) f(x) dx with
// f(x) = exp(-hk (1 - r)/(2 (1 + r))) / r, r = sqrt(1 - x^2); the Taylor part 1 + c x^2 + c d x^4 of
// f is integrated in closed form, the rest by Gauss-Legendre. Returns the integral term only.
double CorrelatedNormal::upper_high(double h, double k) const {
  const double as = scale_ * scale_;
  const double a = scale_;
  const double bs = (h - k) * (h - k);
  const double hk = h * k;
  const double c = (4.0 - hk) / 8.0;
  const double d = (12.0 - hk) / 16.0;
  double integral = 0.0;
  const double e0 = -(bs / as + hk) / 2.0;
  if (e0 > -100.0) {
    integral = a * std::exp(e0) * (1.0 - c * (bs - as) * (1.0 - d * bs / 5.0) / 3.0 + c * d * as * as / 5.0);
  }
  if (hk > -100.0) {
    const double b = std::sqrt(bs);
    integral -= std::exp(-hk / 2.0) * kSqrt2Pi * normal_cdf(-b / a) * b * (1.0 - c * bs * (1.0 - d * bs / 5.0) / 3.0);
  }
  for (int i = 0; i < nodes_; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const double xs = a_[u];
    const double e = -(bs / xs + hk) / 2.0;
    if (e > -100.0) {
      integral += w_[u] * std::exp(e) * (std::exp(-hk * g_[u]) / b_[u] - (1.0 + c * xs * (1.0 + d * xs)));
    }
  }
  return integral / (2.0 * kPi);
}

double CorrelatedNormal::upper(double h, double k) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (std::isnan(h) || std::isnan(k)) return std::numeric_limits<double>::quiet_NaN();
  if (h == kInf || k == kInf) return 0.0;
  if (h == -kInf) return normal_cdf(-k);
  if (k == -kInf) return normal_cdf(-h);
  double value = 0.0;
  switch (branch_) {
    case Branch::independent:
      value = normal_cdf(-h) * normal_cdf(-k);
      break;
    case Branch::plackett:
      value = normal_cdf(-h) * normal_cdf(-k) + plackett_term(h, k);
      break;
    case Branch::high:
      if (rho_ > 0.0) {
        value = normal_cdf(-std::max(h, k)) - upper_high(h, k);
      } else {
        // L(h, k; rho) = Phi(-h) - L(h, -k; -rho)
        value = (h < -k ? normal_interval(h, -k) : 0.0) + upper_high(h, -k);
      }
      break;
    case Branch::degenerate:
      value = rho_ > 0.0 ? normal_cdf(-std::max(h, k)) : (h < -k ? normal_interval(h, -k) : 0.0);
      break;
  }
  return std::clamp(value, 0.0, std::min(normal_cdf(-h), normal_cdf(-k)));
}

double CorrelatedNormal::rectangle(double a1, double b1, double a2, double b2) const {
  if (!(b1 > a1) || !(b2 > a2)) return 0.0;
  const double m1 = normal_interval(a1, b1);
  const double m2 = normal_interval(a2, b2);
  double value = 0.0;
  if (branch_ == Branch::independent) {
    return m1 * m2;
  }
  if (branch_ == Branch::plackett) {
    // The Phi(-h)Phi(-k) parts of the four corners sum to the product of the marginals.
    const double h[4] = {a1, b1, a1, b1};
    const double k[4] = {a2, a2, b2, b2};
    double t[4];
    plackett_terms(h, k, 4, t);
    value = m1 * m2 + t[0] - t[1] - t[2] + t[3];
  } else {
    value = upper(a1, a2) - upper(b1, a2) - upper(a1, b2) + upper(b1, b2);
  }
  return std::clamp(value, 0.0, std::min(m1, m2));
}

double bvn_upper(double h, double k, double rho) { return CorrelatedNormal(rho).upper(h, k); }

double bvn_cdf(double x, double y, double rho) { return CorrelatedNormal(rho).cdf(x, y); }

}  // namespace uap::risk
