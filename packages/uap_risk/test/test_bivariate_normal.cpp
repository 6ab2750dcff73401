// Tests of bivariate_normal.hpp: Genz's method against closed forms and a fine 1-D quadrature.
#include "uap_risk/bivariate_normal.hpp"

#include "../src/plackett_kernel.hpp"  // internal kernels of the hot path

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

namespace uap::risk {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// P(X < x, Y < y) = int_{-inf}^{x} phi(t) Phi((y - rho t) / sqrt(1 - rho^2)) dt, composite Simpson
// on a fine grid: slow, independent of the method under test.
double reference_cdf(double x, double y, double rho) {
  const double lo = -12.0;
  const double hi = std::min(x, 12.0);
  if (hi <= lo) return 0.0;
  const int n = 200000;
  const double h = (hi - lo) / n;
  const double q = std::sqrt(1.0 - rho * rho);
  double s = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double t = lo + i * h;
    const double f = std::exp(-t * t / 2.0) / std::sqrt(2.0 * std::numbers::pi) * normal_cdf((y - rho * t) / q);
    s += (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0)) * f;
  }
  return s * h / 3.0;
}

TEST(NormalCdf, KnownValues) {
  EXPECT_NEAR(normal_cdf(0.0), 0.5, 1e-16);
  EXPECT_NEAR(normal_cdf(1.959963984540054), 0.975, 1e-15);
  EXPECT_NEAR(normal_cdf(-8.0), 6.220960574271785e-16, 1e-28);
  EXPECT_EQ(normal_cdf(-kInf), 0.0);
  EXPECT_EQ(normal_cdf(kInf), 1.0);
}

TEST(NormalCdf, BatchedKernelMatchesErfc) {
  // The hot path's Phi (Hart / West rational approximation, vectorised where the CPU allows).
  std::vector<double> x;
  for (double v = -40.0; v <= 40.0; v += 0.0137) x.push_back(v);
  for (double v : {-kInf, kInf, 0.0, -0.0, 7.0710678118654, 7.0710678118655, -7.0710678118655}) x.push_back(v);
  std::vector<double> out(x.size());
  detail::normal_cdf_batch(x.data(), static_cast<int>(x.size()), out.data());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double ref = normal_cdf(x[i]);
    EXPECT_NEAR(out[i], ref, 4e-16) << x[i];
    if (x[i] < -1.0 && ref > 1e-300) {  // lower tail: relative accuracy too
      EXPECT_NEAR(out[i] / ref, 1.0, 1e-8) << x[i];
    }
    EXPECT_NEAR(out[i], detail::normal_cdf_hart(x[i]), 1e-14 * std::max(out[i], 1e-300)) << x[i];
  }
}

TEST(NormalInterval, TailsKeepPrecision) {
  // Both bounds deep in the upper tail: 1 - Phi would lose every digit.
  const double p = normal_interval(9.0, 10.0);
  EXPECT_GT(p, 1e-19);
  EXPECT_NEAR(p, normal_cdf(-9.0) - normal_cdf(-10.0), 1e-30);
  EXPECT_EQ(normal_interval(1.0, 1.0), 0.0);
  EXPECT_EQ(normal_interval(2.0, 1.0), 0.0);
  EXPECT_NEAR(normal_interval(-kInf, kInf), 1.0, 1e-16);
}

TEST(BivariateNormal, OriginClosedForm) {
  // Phi2(0, 0; rho) = 1/4 + asin(rho) / (2 pi), across every branch of the method.
  for (double rho : {-0.9999, -0.999, -0.95, -0.925, -0.8, -0.5, -0.2, 0.0, 0.1, 0.3, 0.6, 0.75, 0.9, 0.93, 0.99, 0.999}) {
    EXPECT_NEAR(bvn_cdf(0.0, 0.0, rho), 0.25 + std::asin(rho) / (2.0 * std::numbers::pi), 1e-14) << rho;
  }
}

TEST(BivariateNormal, IndependentIsProduct) {
  for (double x : {-3.0, -0.5, 0.7, 2.5}) {
    for (double y : {-1.5, 0.0, 1.2}) EXPECT_NEAR(bvn_cdf(x, y, 0.0), normal_cdf(x) * normal_cdf(y), 1e-15);
  }
}

TEST(BivariateNormal, MatchesQuadratureOverAllBranches) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  for (double rho : {0.05, -0.29, 0.31, -0.6, 0.74, 0.76, -0.9, 0.926, -0.95, 0.99, -0.99, 0.999, -0.999}) {
    for (int i = 0; i < 12; ++i) {
      const double x = u(rng);
      const double y = u(rng);
      EXPECT_NEAR(bvn_cdf(x, y, rho), reference_cdf(x, y, rho), 2e-12) << "rho " << rho << " x " << x << " y " << y;
    }
  }
}

TEST(BivariateNormal, SymmetryAndReflection) {
  for (double rho : {-0.97, -0.4, 0.2, 0.8, 0.995}) {
    const CorrelatedNormal n(rho);
    const CorrelatedNormal m(-rho);
    for (double h : {-1.3, 0.2, 2.1}) {
      for (double k : {-0.7, 0.4, 1.9}) {
        EXPECT_NEAR(n.upper(h, k), n.upper(k, h), 1e-15);
        // P(X > h, Y > k; rho) = P(X > h) - P(X > h, -Y > -k; rho) = Phi(-h) - L(h, -k; -rho)
        EXPECT_NEAR(n.upper(h, k), normal_cdf(-h) - m.upper(h, -k), 1e-14);
      }
    }
  }
}

TEST(BivariateNormal, PerfectCorrelationLimits) {
  EXPECT_NEAR(bvn_upper(0.3, -0.2, 1.0), normal_cdf(-0.3), 1e-15);
  EXPECT_NEAR(bvn_upper(-0.5, -0.2, -1.0), normal_cdf(0.2) - normal_cdf(-0.5), 1e-15);
  EXPECT_EQ(bvn_upper(0.5, 0.2, -1.0), 0.0);
  // Continuity into the limit.
  EXPECT_NEAR(bvn_upper(0.3, -0.2, 1.0 - 1e-10), normal_cdf(-0.3), 1e-5);
}

TEST(BivariateNormal, InfiniteBounds) {
  const CorrelatedNormal n(0.6);
  EXPECT_NEAR(n.upper(-kInf, 0.4), normal_cdf(-0.4), 1e-16);
  EXPECT_NEAR(n.upper(0.4, -kInf), normal_cdf(-0.4), 1e-16);
  EXPECT_EQ(n.upper(kInf, 0.4), 0.0);
  EXPECT_NEAR(n.upper(-kInf, -kInf), 1.0, 1e-16);
  EXPECT_TRUE(std::isnan(n.upper(std::nan(""), 0.0)));
}

TEST(BivariateNormal, RectangleIsInclusionExclusion) {
  for (double rho : {-0.999, -0.93, -0.5, 0.0, 0.2, 0.7, 0.95, 0.999}) {
    const CorrelatedNormal n(rho);
    const double a1 = -0.8, b1 = 1.4, a2 = -2.0, b2 = 0.3;
    const double expected = n.cdf(b1, b2) - n.cdf(a1, b2) - n.cdf(b1, a2) + n.cdf(a1, a2);
    EXPECT_NEAR(n.rectangle(a1, b1, a2, b2), expected, 1e-14) << rho;
    EXPECT_NEAR(n.rectangle(-kInf, kInf, -kInf, kInf), 1.0, 1e-14);
    EXPECT_NEAR(n.rectangle(-kInf, kInf, a2, b2), normal_interval(a2, b2), 1e-14);
    EXPECT_EQ(n.rectangle(1.0, 0.5, a2, b2), 0.0);
  }
}

}  // namespace
}  // namespace uap::risk
