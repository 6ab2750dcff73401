// Boundary conditions of the quartic and quintic polynomials.
#include "uap_sampling_planner/polynomial.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace uap::planning {

TEST(Polynomial, QuinticMeetsAllSixBoundaryConditions) {
  for (const double T : {0.5, 2.0, 3.0, 7.5}) {
    const Polynomial5 p = quintic(1.0, -0.5, 0.3, 3.5, 0.2, -0.1, T);
    EXPECT_NEAR(p.value(0.0), 1.0, 1e-12);
    EXPECT_NEAR(p.d1(0.0), -0.5, 1e-12);
    EXPECT_NEAR(p.d2(0.0), 0.3, 1e-12);
    EXPECT_NEAR(p.value(T), 3.5, 1e-9);
    EXPECT_NEAR(p.d1(T), 0.2, 1e-9);
    EXPECT_NEAR(p.d2(T), -0.1, 1e-9);
  }
}

TEST(Polynomial, QuarticMeetsStartAndEndVelocityAcceleration) {
  for (const double T : {0.5, 3.0, 6.0}) {
    const Polynomial5 p = quartic(10.0, 12.0, -1.0, 5.0, 0.0, T);
    EXPECT_NEAR(p.value(0.0), 10.0, 1e-12);
    EXPECT_NEAR(p.d1(0.0), 12.0, 1e-12);
    EXPECT_NEAR(p.d2(0.0), -1.0, 1e-12);
    EXPECT_NEAR(p.d1(T), 5.0, 1e-9);
    EXPECT_NEAR(p.d2(T), 0.0, 1e-9);
    EXPECT_EQ(p.c[5], 0.0);
  }
}

TEST(Polynomial, DerivativesMatchFiniteDifferences) {
  const Polynomial5 p = quintic(0.0, 1.0, 0.5, 2.0, 0.0, 0.0, 3.0);
  const double h = 1e-5;
  for (const double x : {0.3, 1.1, 2.7}) {
    EXPECT_NEAR(p.d1(x), (p.value(x + h) - p.value(x - h)) / (2 * h), 1e-6);
    EXPECT_NEAR(p.d2(x), (p.d1(x + h) - p.d1(x - h)) / (2 * h), 1e-6);
    EXPECT_NEAR(p.d3(x), (p.d2(x + h) - p.d2(x - h)) / (2 * h), 1e-6);
  }
}

TEST(Polynomial, ConstantVelocityIsExact) {
  const Polynomial5 p = quartic(0.0, 10.0, 0.0, 10.0, 0.0, 3.0);
  EXPECT_NEAR(p.value(3.0), 30.0, 1e-12);
  EXPECT_NEAR(p.d2(1.5), 0.0, 1e-12);
}

TEST(Polynomial, NonPositiveDurationThrows) {
  EXPECT_THROW((void)quintic(0, 0, 0, 1, 0, 0, 0.0), std::invalid_argument);
  EXPECT_THROW((void)quartic(0, 0, 0, 1, 0, -1.0), std::invalid_argument);
}

}  // namespace uap::planning
