// The univariate and bivariate standard normal distribution functions (Genz's BVND method) and
// the probability of a rectangle under a correlated standard bivariate normal.
#pragma once

#include <array>

namespace uap::risk {

/// Phi(x), the standard normal CDF.
[[nodiscard]] double normal_cdf(double x);

/// P(a < Z < b) for a standard normal Z; a, b may be +-infinity. Accurate in both tails.
[[nodiscard]] double normal_interval(double a, double b);

/// The correlation-dependent part of Genz's method (Gauss-Legendre nodes of Plackett's or of the
/// Drezner-Wesolowsky integral), computed once per correlation and reused for every corner of
/// every rectangle that shares it. rho is clamped to [-1, 1].
class CorrelatedNormal {
 public:
  explicit CorrelatedNormal(double rho);

  [[nodiscard]] double rho() const { return rho_; }
  /// L(h, k) = P(X > h, Y > k); h, k may be +-infinity.
  [[nodiscard]] double upper(double h, double k) const;
  /// P(X < x, Y < y).
  [[nodiscard]] double cdf(double x, double y) const { return upper(-x, -y); }
  /// P(a1 < X < b1, a2 < Y < b2) (a <= b; bounds may be +-infinity), by inclusion-exclusion of the
  /// four corners; in the low-correlation branch the product of the marginals is split off so
  /// only the correlation terms of the finite corners are integrated.
  [[nodiscard]] double rectangle(double a1, double b1, double a2, double b2) const;

  /// True in the Plackett branch (1e-14 <= |rho| < 0.925), where plackett_terms() applies.
  [[nodiscard]] bool plackett() const { return branch_ == Branch::plackett; }
  /// The correlation parts L(h, k) - Phi(-h) Phi(-k) of n <= 12 corners at once (Plackett branch
  /// only): out[q] for (h[q], k[q]); 0 for infinite or negligible corners. Vectorised where the CPU
  /// has AVX2/FMA.
  void plackett_terms(const double* h, const double* k, int n, double* out) const;

 private:
  enum class Branch { independent, plackett, high, degenerate };
  [[nodiscard]] double plackett_term(double h, double k) const;  // without Phi(-h)Phi(-k)
  [[nodiscard]] double upper_high(double h, double k) const;      // rho > 0.925 (after reflection)

  static constexpr int kMaxNodes = 20;
  double rho_ = 0.0;
  Branch branch_ = Branch::independent;
  int nodes_ = 0;
  // Plackett branch: exponent of node i is a_[i] * h k - b_[i] * (h^2 + k^2) / 2, weight w_[i].
  // High branch: x_i^2, sqrt(1 - x_i^2), (1 - r_i)/(2 (1 + r_i)), weight; a = sqrt(1 - rho^2).
  // Only the first nodes_ entries are set and read (left uninitialised: the constructor is hot).
  std::array<double, kMaxNodes> a_;
  std::array<double, kMaxNodes> b_;
  std::array<double, kMaxNodes> w_;
  std::array<double, kMaxNodes> g_;
  double scale_ = 0.0;  // asin(rho) / (4 pi) (Plackett) or sqrt(1 - rho^2) (high)
};

/// L(h, k; rho) = P(X > h, Y > k) for a standard bivariate normal with correlation rho.
[[nodiscard]] double bvn_upper(double h, double k, double rho);
/// P(X < x, Y < y; rho).
[[nodiscard]] double bvn_cdf(double x, double y, double rho);

}  // namespace uap::risk
