// Tests of calibration.hpp: moment matching equals the sample mean / covariance of samples drawn
// from the mixture; the calibrated SAU and EU-only fits.
#include "uap_risk/calibration.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <random>
#include <vector>

namespace uap::risk {
namespace {

using core::Mat2;
using core::Vec2;

std::vector<MixtureComponent> ensemble() {
  std::vector<MixtureComponent> c(5);
  const double xs[] = {10.0, 10.6, 9.7, 10.2, 11.0};
  const double ys[] = {2.0, 2.4, 1.5, 2.1, 2.8};
  for (int m = 0; m < 5; ++m) {
    c[static_cast<std::size_t>(m)].weight = 0.2;
    c[static_cast<std::size_t>(m)].mean = Vec2(xs[m], ys[m]);
    Mat2 cov;
    cov << 0.3 + 0.1 * m, 0.05 * m, 0.05 * m, 0.2 + 0.05 * m;
    c[static_cast<std::size_t>(m)].cov = cov;
  }
  return c;
}

TEST(Calibration, MomentMatchingEqualsMixtureSampleMoments) {
  auto comps = ensemble();
  // Unequal weights too (a members x modes mixture).
  comps[0].weight = 0.4;
  comps[1].weight = 0.1;
  comps[2].weight = 0.1;
  comps[3].weight = 0.25;
  comps[4].weight = 0.15;
  const core::Gaussian2 g = moment_match(comps);

  std::mt19937_64 rng(11);
  std::discrete_distribution<int> pick({0.4, 0.1, 0.1, 0.25, 0.15});
  std::normal_distribution<double> n01;
  constexpr int kN = 2000000;
  Vec2 sum = Vec2::Zero();
  Mat2 sum2 = Mat2::Zero();
  std::vector<Mat2> chol;
  for (const auto& c : comps) chol.push_back(Eigen::LLT<Mat2>(c.cov).matrixL());
  for (int i = 0; i < kN; ++i) {
    const int k = pick(rng);
    const Vec2 x = comps[static_cast<std::size_t>(k)].mean + chol[static_cast<std::size_t>(k)] * Vec2(n01(rng), n01(rng));
    sum += x;
    sum2 += x * x.transpose();
  }
  const Vec2 mean = sum / kN;
  const Mat2 cov = sum2 / kN - mean * mean.transpose();
  EXPECT_NEAR(g.mean.x(), mean.x(), 3e-3);
  EXPECT_NEAR(g.mean.y(), mean.y(), 3e-3);
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) EXPECT_NEAR(g.cov(i, j), cov(i, j), 6e-3) << i << j;
  }
}

TEST(Calibration, EquationsTwelveToFifteen) {
  const auto comps = ensemble();
  Vec2 mu = Vec2::Zero();
  Mat2 second = Mat2::Zero();
  Mat2 avg = Mat2::Zero();
  for (const auto& c : comps) {
    mu += c.mean / 5.0;
    second += (c.cov + c.mean * c.mean.transpose()) / 5.0;
    avg += c.cov / 5.0;
  }
  const core::Gaussian2 g = moment_match(comps);
  EXPECT_LT((g.mean - mu).norm(), 1e-12);
  EXPECT_LT((g.cov - (second - mu * mu.transpose())).norm(), 1e-10);
  const core::Gaussian2 s = calibrated_sau(comps);
  EXPECT_LT((s.mean - mu).norm(), 1e-12);
  EXPECT_LT((s.cov - avg).norm(), 1e-12);
  // Total uncertainty = aleatoric + epistemic spread: calib covers calib_sau.
  EXPECT_GT((g.cov - s.cov).determinant(), 0.0);
}

TEST(Calibration, EuOnlyIsTheDiagonalSpreadOfTheMeans) {
  const auto comps = ensemble();
  const core::Gaussian2 g = eu_only_fit(comps);
  double vx = 0.0;
  double vy = 0.0;
  for (const auto& c : comps) {
    vx += (c.mean.x() - g.mean.x()) * (c.mean.x() - g.mean.x()) / 5.0;
    vy += (c.mean.y() - g.mean.y()) * (c.mean.y() - g.mean.y()) / 5.0;
  }
  EXPECT_NEAR(g.cov(0, 0), vx, 1e-12);
  EXPECT_NEAR(g.cov(1, 1), vy, 1e-12);
  EXPECT_EQ(g.cov(0, 1), 0.0);
  EXPECT_EQ(g.cov(1, 0), 0.0);
}

TEST(Calibration, SingleMemberIsItself) {
  std::vector<MixtureComponent> one{ensemble()[2]};
  one[0].weight = 1.0;
  const core::Gaussian2 g = moment_match(one);
  EXPECT_LT((g.mean - one[0].mean).norm(), 1e-15);
  EXPECT_LT((g.cov - one[0].cov).norm(), 1e-15);
}

TEST(Calibration, RejectsZeroWeights) {
  auto comps = ensemble();
  for (auto& c : comps) c.weight = 0.0;
  EXPECT_THROW((void)moment_match(comps), std::invalid_argument);
}

}  // namespace
}  // namespace uap::risk
