// Tests of collision_probability.hpp: exact rectangle masses against Monte Carlo (10^6 samples,
// 1,000 random cases), the fused hot-path form against the literal 3 x 3 form, degenerate Sigma.
#include "uap_risk/collision_probability.hpp"

#include "uap_risk/bivariate_normal.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace uap::risk {
namespace {

constexpr double kPi = std::numbers::pi;

/// One bank of standard-normal pairs (Box-Muller), reused for every case by an affine map.
struct NormalBank {
  std::vector<double> z1;
  std::vector<double> z2;
  explicit NormalBank(std::size_t n, std::uint64_t seed) : z1(n), z2(n) {
    std::mt19937_64 rng(seed);
    const double scale = 1.0 / 18446744073709551616.0;  // 2^-64
    for (std::size_t i = 0; i < n; ++i) {
      const double u1 = (static_cast<double>(rng()) + 0.5) * scale;
      const double u2 = static_cast<double>(rng()) * scale;
      const double r = std::sqrt(-2.0 * std::log(u1));
      z1[i] = r * std::cos(2.0 * kPi * u2);
      z2[i] = r * std::sin(2.0 * kPi * u2);
    }
  }
};

/// Fraction of samples of N(mean, cov) inside rect: samples mapped straight into the rect frame.
double monte_carlo(const NormalBank& bank, const Vec2& mean, const Mat2& cov, const OrientedBox& rect) {
  const Eigen::LLT<Mat2> llt(cov);
  const Mat2 L = llt.matrixL();
  const double c = std::cos(rect.yaw);
  const double s = std::sin(rect.yaw);
  Mat2 Rt;
  Rt << c, s, -s, c;
  const Vec2 m = Rt * (mean - rect.center);
  const Mat2 A = Rt * L;
  const double hl = rect.length / 2.0;
  const double hw = rect.width / 2.0;
  const double a11 = A(0, 0), a12 = A(0, 1), a21 = A(1, 0), a22 = A(1, 1);
  const double m1 = m.x(), m2 = m.y();
  const std::size_t n = bank.z1.size();
  const double* z1 = bank.z1.data();
  const double* z2 = bank.z2.data();
  std::size_t inside = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double u1 = m1 + a11 * z1[i] + a12 * z2[i];
    const double u2 = m2 + a21 * z1[i] + a22 * z2[i];
    inside += static_cast<std::size_t>(std::abs(u1) <= hl) & static_cast<std::size_t>(std::abs(u2) <= hw);
  }
  return static_cast<double>(inside) / static_cast<double>(n);
}

Mat2 covariance(double sx, double sy, double rho) {
  Mat2 c;
  c << sx * sx, rho * sx * sy, rho * sx * sy, sy * sy;
  return c;
}

/// A near-singular covariance: variance `major` along heading `theta`, `major * ratio` across it.
Mat2 line_covariance(double theta, double major, double ratio) {
  const Mat2 R = Eigen::Rotation2Dd(theta).toRotationMatrix();
  Mat2 D = Mat2::Zero();
  D(0, 0) = major;
  D(1, 1) = major * ratio;
  Mat2 cov = R * D * R.transpose();
  cov(1, 0) = cov(0, 1);
  return cov;
}

/// A random ego footprint (4.508 m x 1.61 m) and obstacle centre and heading: both centres uniform
/// in [-extent_x, extent_x] x [-extent_y, extent_y], both headings in [-pi, pi].
struct RandomPose {
  OrientedBox ego;
  Vec2 center;
  double yaw = 0.0;
};

RandomPose random_pose(std::mt19937_64& rng, double extent_x, double extent_y) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RandomPose r;
  r.ego.center = Vec2(extent_x * u(rng), extent_y * u(rng));
  r.ego.yaw = kPi * u(rng);
  r.ego.length = 4.508;
  r.ego.width = 1.61;
  r.center = Vec2(extent_x * u(rng), extent_y * u(rng));
  r.yaw = kPi * u(rng);
  return r;
}

TEST(RectangleProbability, MatchesMonteCarloOnThousandRandomCases) {
  constexpr std::size_t kSamples = 1000000;
  const NormalBank bank(kSamples, 20240601);
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const auto log_uniform = [&](double lo, double hi) { return lo * std::pow(hi / lo, uni(rng)); };
  int checked_nontrivial = 0;
  for (int i = 0; i < 1000; ++i) {
    // Sigma: anisotropic, rotated, correlated up to +-0.99; every 5th case near-singular.
    const double sx = log_uniform(0.05, 3.0);
    const double sy = log_uniform(0.05, 3.0);
    double rho = (2.0 * uni(rng) - 1.0) * 0.99;
    Mat2 cov = covariance(sx, sy, rho);
    if (i % 5 == 4) {
      const double theta = uni(rng) * kPi;
      const double major = log_uniform(0.1, 4.0);
      cov = line_covariance(theta, major, log_uniform(1e-8, 1e-4));
    }
    OrientedBox rect;
    rect.yaw = (2.0 * uni(rng) - 1.0) * kPi;
    rect.length = log_uniform(0.3, 5.0);
    rect.width = log_uniform(0.3, 2.5);
    const Vec2 mean(10.0 * uni(rng) - 5.0, 10.0 * uni(rng) - 5.0);
    // Placement: inside, overlapping the edge, or far from the mean.
    const double scale = std::sqrt(cov.trace());
    const int placement = i % 3;
    const double dist = placement == 0 ? 0.2 * uni(rng) * rect.width
                        : placement == 1 ? (0.5 + uni(rng)) * (rect.length / 2.0 + scale)
                                         : (3.0 + 3.0 * uni(rng)) * (rect.length / 2.0 + scale);
    const double dir = 2.0 * kPi * uni(rng);
    rect.center = mean + dist * Vec2(std::cos(dir), std::sin(dir));

    const double exact = rectangle_probability(mean, cov, rect);
    const double mc = monte_carlo(bank, mean, cov, rect);
    // The hot path's form (batched Phi, fused rectangles) on the same rectangle: an obstacle of
    // length 0 puts its three Gaussians on the mean, so P is the rectangle's mass.
    const double fused = collision_probability(EgoBox::of(rect), ObstacleGaussian::from(mean, 0.0, 0.0, cov));
    EXPECT_NEAR(fused, exact, 1e-12) << "case " << i;
    const double se = std::sqrt(std::max(exact * (1.0 - exact), 0.0) / kSamples);
    ASSERT_GE(exact, 0.0);
    ASSERT_LE(exact, 1.0);
    EXPECT_LE(std::abs(exact - mc), std::max(4.0 * se, 1e-4))
        << "case " << i << ": exact " << exact << " mc " << mc << " cov [" << cov(0, 0) << " " << cov(0, 1) << "; "
        << cov(1, 1) << "] rect " << rect.center.transpose() << " yaw " << rect.yaw;
    if (exact > 1e-3 && exact < 0.999) ++checked_nontrivial;
  }
  // The cases must exercise the interesting range, not only zeros and ones.
  EXPECT_GT(checked_nontrivial, 300);
}

TEST(RectangleProbability, AxisAlignedIsProductOfMarginals) {
  const Mat2 cov = covariance(0.7, 1.3, 0.0);
  OrientedBox r;
  r.center = Vec2(0.4, -0.9);
  r.length = 2.0;
  r.width = 1.0;
  const double expected = normal_interval((-0.6) / 0.7, 1.4 / 0.7) * normal_interval((-1.4) / 1.3, (-0.4) / 1.3);
  EXPECT_NEAR(rectangle_probability(Vec2::Zero(), cov, r), expected, 1e-14);
}

TEST(RectangleProbability, RotatingTheSceneChangesNothing) {
  const Mat2 cov = covariance(0.9, 0.4, 0.6);
  OrientedBox r;
  r.center = Vec2(1.0, 0.5);
  r.yaw = 0.3;
  r.length = 3.0;
  r.width = 1.2;
  const Vec2 mean(0.2, 0.1);
  const double p0 = rectangle_probability(mean, cov, r);
  for (double a : {0.4, 1.7, -2.5}) {
    const Eigen::Rotation2Dd R(a);
    const Mat2 Rm = R.toRotationMatrix();
    OrientedBox q = r;
    q.center = Rm * r.center;
    q.yaw = r.yaw + a;
    EXPECT_NEAR(rectangle_probability(Rm * mean, Rm * cov * Rm.transpose(), q), p0, 1e-13);
  }
}

TEST(RectangleProbability, SingularCovarianceIsALineDistribution) {
  // All mass on the x axis: the mass is the x-interval's, if the rectangle covers y = 0.
  Mat2 cov = Mat2::Zero();
  cov(0, 0) = 1.0;
  OrientedBox r;
  r.center = Vec2(0.5, 0.2);
  r.length = 2.0;
  r.width = 1.0;
  EXPECT_NEAR(rectangle_probability(Vec2::Zero(), cov, r), normal_interval(-0.5, 1.5), 1e-12);
  r.center = Vec2(0.5, 0.8);  // y = 0 outside the rectangle
  EXPECT_EQ(rectangle_probability(Vec2::Zero(), cov, r), 0.0);
  // Rotated line (rho = +-1 in the rectangle frame) stays finite and within [0, 1].
  const Eigen::Rotation2Dd R(0.7);
  const Mat2 rot = R.toRotationMatrix() * cov * R.toRotationMatrix().transpose();
  r.center = Vec2(0.3, 0.1);
  const double p = rectangle_probability(Vec2::Zero(), rot, r);
  EXPECT_TRUE(std::isfinite(p));
  EXPECT_GT(p, 0.0);
  EXPECT_LT(p, 1.0);
}

TEST(CollisionProbability, FusedEqualsTheLiteralThreeByThree) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 300; ++i) {
    const RandomPose r = random_pose(rng, 3.0, 3.0);
    const double len = 4.0 + u(rng);
    const Mat2 cov = covariance(0.2 + std::abs(u(rng)), 0.2 + std::abs(u(rng)), 0.995 * u(rng));
    const double literal = collision_probability_reference(r.ego, r.center, r.yaw, len, cov);
    const double fused = collision_probability(EgoBox::of(r.ego), ObstacleGaussian::from(r.center, r.yaw, len, cov));
    EXPECT_NEAR(fused, literal, 1e-12) << i;
    EXPECT_GE(fused, 0.0);
    EXPECT_LE(fused, 1.0 + 1e-12);
  }
}

TEST(CollisionProbability, ThreeByThreeMassesAreTheRectangles) {
  OrientedBox ego;
  ego.center = Vec2(0.0, 0.0);
  ego.length = 4.5;
  ego.width = 1.8;
  const Mat2 cov = covariance(0.3, 0.3, 0.0);
  // Obstacle of length 3 at the ego's centre, aligned: its rear Gaussian sits at x = -1.5, in the
  // rear rectangle [-2.25, -0.75]; the centre one in the middle rectangle; the front one in front.
  const auto m = rectangle_masses(ego, Vec2::Zero(), 0.0, 3.0, cov);
  EXPECT_GT(m[0][0], 0.9);
  EXPECT_GT(m[1][1], 0.9);
  EXPECT_GT(m[2][2], 0.9);
  EXPECT_LT(m[0][2], 1e-6);
  const double p = collision_probability_reference(ego, Vec2::Zero(), 0.0, 3.0, cov);
  EXPECT_NEAR(p, (m[0][0] + m[0][1] + m[0][2] + m[1][0] + m[1][1] + m[1][2] + m[2][0] + m[2][1] + m[2][2]) / 3.0, 1e-15);
  EXPECT_GT(p, 0.95);
}

TEST(CollisionProbability, BoundIsNeverBelowTheProbability) {
  // total() skips a step when this bound cannot raise the running maximum, so it must hold for
  // every geometry: near and far, rotated, elongated, correlated and singular covariances.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int tight = 0;
  for (int i = 0; i < 20000; ++i) {
    const RandomPose r = random_pose(rng, 6.0, 4.0);
    const double len = i % 7 == 0 ? 0.0 : 4.5 + u(rng);
    Mat2 cov = covariance(0.05 + 1.5 * std::abs(u(rng)), 0.05 + 1.5 * std::abs(u(rng)), 0.999 * u(rng));
    if (i % 5 == 0) {  // near-singular
      const double theta = kPi * u(rng);
      cov = line_covariance(theta, 0.1 + std::abs(u(rng)), 1e-7);
    }
    const EgoBox e = EgoBox::of(r.ego);
    const ObstacleGaussian g = ObstacleGaussian::from(r.center, r.yaw, len, cov);
    const double p = collision_probability(e, g);
    const double b = collision_probability_bound(e, g);
    // P itself is accurate to ~1e-13 absolute (the quadrature), so below that it is noise.
    ASSERT_GE(b, p - 2e-13) << "case " << i;
    if (p > 1e-10) {
      ASSERT_GE(b, p) << "case " << i;
    }
    if (b == 0.0) {
      ASSERT_LE(p, 2e-13) << "case " << i;  // 0 only by the tail clip
    }
    if (p > 1e-6 && b < 3.0 * p) ++tight;
  }
  // Useful as well as valid: within a factor of 3 of P for most non-negligible cases.
  EXPECT_GT(tight, 5000);
}

TEST(CollisionProbability, FarIsExactlyZero) {
  OrientedBox ego;
  ego.length = 4.5;
  ego.width = 1.8;
  const Mat2 cov = covariance(0.5, 0.5, 0.3);
  EXPECT_EQ(collision_probability(EgoBox::of(ego), ObstacleGaussian::from(Vec2(30.0, 0.0), 0.0, 4.5, cov)), 0.0);
}

}  // namespace
}  // namespace uap::risk
