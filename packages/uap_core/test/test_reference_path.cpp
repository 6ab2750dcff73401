// Tests of reference_path.hpp: geometry of the path, point and full-state Frenet conversions,
// agreement with finite differences, and the projection domain.
#include "uap_core/reference_path.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>

using namespace uap::core;

namespace {

constexpr double kPi = std::numbers::pi;

std::vector<Vec2> straight(double len) {
  std::vector<Vec2> p;
  for (double x = 0.0; x <= len + 1e-9; x += 10.0) p.emplace_back(x, 0.5 * x);
  return p;
}

/// Counter-clockwise arc of radius r from angle a0 to a1 around c.
std::vector<Vec2> arc(const Vec2& c, double r, double a0, double a1, int n = 400) {
  std::vector<Vec2> p;
  for (int i = 0; i < n; ++i) {
    const double a = a0 + (a1 - a0) * i / (n - 1);
    p.push_back(c + r * Vec2(std::cos(a), std::sin(a)));
  }
  return p;
}

/// kappa(s) = k0 + k1 s, integrated finely (a clothoid), plus an S-bend back.
std::vector<Vec2> clothoid(double len, double k0, double k1) {
  std::vector<Vec2> p{{0.0, 0.0}};
  double x = 0.0;
  double y = 0.0;
  double th = 0.0;
  constexpr double ds = 0.01;
  for (double s = 0.0; s < len; s += ds) {
    const double k = k0 + k1 * (s + 0.5 * ds);
    th += k * ds;
    x += std::cos(th) * ds;
    y += std::sin(th) * ds;
    if (std::fmod(s, 0.2) < ds) p.emplace_back(x, y);
  }
  return p;
}

void point_round_trips(const ReferencePath& path, double max_abs_d, double tol, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> us(0.02 * path.length(), 0.98 * path.length());
  std::uniform_real_distribution<double> ud(-max_abs_d, max_abs_d);
  double worst_xy = 0.0;
  double worst_sd = 0.0;
  for (int i = 0; i < n; ++i) {
    const FrenetPoint f{us(rng), ud(rng)};
    const Vec2 p = path.to_cartesian(f);
    const FrenetPoint g = path.to_frenet(p);                  // global search
    const FrenetPoint h = path.to_frenet(p, f.s + 0.7);      // local search from a nearby hint
    const Vec2 q = path.to_cartesian(g);
    worst_xy = std::max(worst_xy, (q - p).norm());
    worst_sd = std::max({worst_sd, std::abs(g.s - f.s), std::abs(g.d - f.d), std::abs(h.s - f.s), std::abs(h.d - f.d)});
  }
  EXPECT_LT(worst_xy, tol);
  EXPECT_LT(worst_sd, tol);
}

}  // namespace

TEST(ReferencePath, RejectsBadInput) {
  EXPECT_THROW(ReferencePath({{0, 0}}), std::invalid_argument);
  EXPECT_THROW(ReferencePath({{0, 0}, {0, 0}}), std::invalid_argument);
  EXPECT_THROW(ReferencePath({{0, 0}, {1, 0}}, ReferencePathOptions{0.0, 3}), std::invalid_argument);
  EXPECT_THROW(ReferencePath({{0, 0}, {1, 0}}, ReferencePathOptions{0.5, -1}), std::invalid_argument);
  EXPECT_THROW(ReferencePath({{0, 0}, {std::nan(""), 0}}), std::invalid_argument);
}

TEST(ReferencePath, ResamplesAndKeepsEndpoints) {
  const ReferencePath path(straight(100.0), ReferencePathOptions{0.5, 3});
  EXPECT_NEAR(path.length(), 100.0 * std::sqrt(1.25), 1e-9);
  const auto& s = path.arc_lengths();
  for (std::size_t i = 1; i < s.size(); ++i) EXPECT_NEAR(s[i] - s[i - 1], 0.5, 0.01);
  EXPECT_NEAR((path.points().front() - Vec2(0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((path.points().back() - Vec2(100, 50)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(path.heading(30.0), std::atan2(0.5, 1.0), 1e-12);
  EXPECT_NEAR(path.curvature(30.0), 0.0, 1e-12);
}

TEST(ReferencePath, StraightRoundTripBelowMicrometre) {
  const ReferencePath path(straight(100.0));
  point_round_trips(path, 8.0, 1e-6, 2000, 1);
}

TEST(ReferencePath, CurvedRoundTripBelowMillimetre) {
  // Radius 5 m: curvature 0.2 1/m; d up to 4 m on the inside.
  const ReferencePath circle(arc(Vec2(0, 5), 5.0, -kPi / 2, kPi / 2));
  point_round_trips(circle, 4.0, 1e-3, 2000, 2);
  // Clothoid: curvature from 0 to 0.2 over 40 m.
  const ReferencePath spiral(clothoid(40.0, 0.0, 0.2 / 40.0));
  EXPECT_NEAR(spiral.curvature(spiral.length() - 3.0), 0.2, 0.02);
  point_round_trips(spiral, 3.5, 1e-3, 2000, 3);
  // S-bend: arcs of radius 5 m turning left then right.
  auto s_bend = arc(Vec2(0, 5), 5.0, -kPi / 2, 0.0);
  for (const Vec2& p : arc(Vec2(10, 5), 5.0, kPi, kPi / 2)) s_bend.push_back(Vec2(p.x(), p.y()));
  // second arc is clockwise: reverse the angle order already done by (pi -> pi/2)
  const ReferencePath bend(s_bend);
  point_round_trips(bend, 3.0, 1e-3, 2000, 4);
}

TEST(ReferencePath, CurvatureOfACircle) {
  for (const double r : {5.0, 20.0, 100.0}) {
    const ReferencePath exact(arc(Vec2(0, 0), r, 0.0, kPi, 2000), ReferencePathOptions{0.5, 0});
    const ReferencePath smoothed(arc(Vec2(0, 0), r, 0.0, kPi, 2000));
    for (double f = 0.2; f <= 0.8; f += 0.1) {
      EXPECT_NEAR(exact.curvature(f * exact.length()), 1.0 / r, 0.01 / r);  // resampling onto chords
      // Moving averages shrink a circle slightly (about 1 - 3 ds^2 / (3 r^2) over 3 passes).
      EXPECT_NEAR(smoothed.curvature(f * smoothed.length()), 1.0 / r, 0.02 / r);
      EXPECT_NEAR(exact.curvature_derivative(f * exact.length()), 0.0, 1e-3 / r);
    }
    EXPECT_NEAR(exact.length(), kPi * r, 1e-3 * r);
    // Heading is the tangent of the circle.
    const double s = 0.5 * exact.length();
    const Vec2 p = exact.position(s);
    EXPECT_NEAR(std::cos(exact.heading(s)), -p.y() / r, 1e-4);
    EXPECT_NEAR(std::sin(exact.heading(s)), p.x() / r, 1e-4);
  }
}

TEST(ReferencePath, ThrowsOutsideTheDomain) {
  const ReferencePath line({{0, 0}, {50, 0}});
  EXPECT_THROW((void)line.to_frenet(Vec2(-1.0, 2.0)), FrenetDomainError);
  EXPECT_THROW((void)line.to_frenet(Vec2(51.0, -2.0)), FrenetDomainError);
  EXPECT_THROW((void)line.to_frenet(Vec2(51.0, -2.0), 49.0), FrenetDomainError);
  EXPECT_NO_THROW((void)line.to_frenet(Vec2(0.0, 2.0)));  // exactly on the start normal
  EXPECT_THROW((void)line.to_cartesian(FrenetPoint{-0.5, 0.0}), FrenetDomainError);
  EXPECT_THROW((void)line.to_cartesian(FrenetPoint{50.5, 0.0}), FrenetDomainError);
  try {
    (void)line.to_frenet(Vec2(-3.0, 2.0));
    FAIL();
  } catch (const FrenetDomainError& e) {
    EXPECT_NE(std::string(e.what()).find("before the start"), std::string::npos) << e.what();
  }
  // The inside of a radius-5 circle folds at d = 5.
  const ReferencePath circle(arc(Vec2(0, 5), 5.0, -kPi / 2, kPi / 2));
  // A nearest-point projection never lands past the centre of curvature (the distance has no local
  // minimum there), so the fold shows in the inverse map: d = 5.5 at a radius of 5 m.
  try {
    (void)circle.to_cartesian(FrenetPoint{7.0, 5.5});
    FAIL();
  } catch (const FrenetDomainError& e) {
    EXPECT_NE(std::string(e.what()).find("folds"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)circle.to_cartesian(FrenetPoint{5.0, 5.5}), FrenetDomainError);
  EXPECT_NO_THROW((void)circle.to_cartesian(FrenetPoint{5.0, -5.5}));  // the outside does not fold
  EXPECT_THROW((void)ReferencePath().to_frenet(Vec2(0, 0)), FrenetDomainError);
}

TEST(ReferencePath, FullStateRoundTrip) {
  const ReferencePath path(clothoid(60.0, -0.05, 0.15 / 60.0));
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> us(3.0, path.length() - 3.0);
  std::uniform_real_distribution<double> ud(-2.5, 2.5);
  std::uniform_real_distribution<double> upsi(-1.0, 1.0);
  std::uniform_real_distribution<double> uv(0.5, 25.0);
  std::uniform_real_distribution<double> ua(-4.0, 4.0);
  std::uniform_real_distribution<double> uk(-0.15, 0.15);
  for (int i = 0; i < 1000; ++i) {
    const FrenetPoint f{us(rng), ud(rng)};
    const Vec2 p = path.to_cartesian(f);
    State st;
    st.t_s = 1.5;
    st.x = p.x();
    st.y = p.y();
    st.yaw = wrap_angle(path.heading(f.s) + upsi(rng));
    st.v = uv(rng);
    st.a = ua(rng);
    st.curvature = uk(rng);
    const FrenetState fs = path.to_frenet(st, f.s);
    EXPECT_NEAR(fs.s, f.s, 1e-9);
    EXPECT_NEAR(fs.d, f.d, 1e-9);
    const State back = path.to_cartesian(fs, st.t_s);
    EXPECT_DOUBLE_EQ(back.t_s, st.t_s);
    EXPECT_NEAR(back.x, st.x, 1e-9);
    EXPECT_NEAR(back.y, st.y, 1e-9);
    EXPECT_NEAR(wrap_angle(back.yaw - st.yaw), 0.0, 1e-9);
    EXPECT_NEAR(back.v, st.v, 1e-9);
    EXPECT_NEAR(back.a, st.a, 1e-8);
    EXPECT_NEAR(back.curvature, st.curvature, 1e-9);
    // and the other way round
    const FrenetState again = path.to_frenet(back, fs.s);
    EXPECT_NEAR(again.s_dot, fs.s_dot, 1e-9);
    EXPECT_NEAR(again.s_ddot, fs.s_ddot, 1e-8);
    EXPECT_NEAR(again.d_prime, fs.d_prime, 1e-9);
    EXPECT_NEAR(again.d_pprime, fs.d_pprime, 1e-8);
  }
}

// A car drives a known curve near the path; the converted s_dot, s_ddot, d' and d'' must match finite
// differences of the converted positions over time.
TEST(ReferencePath, FullStateMatchesFiniteDifferences) {
  struct Case {
    ReferencePath path;
    std::function<Vec2(double)> pos;  // the car's position over time
  };
  // Around a radius-25 circle (centre (0, 25)), weaving +-1.5 m while speeding up.
  auto around_circle = [](double t) {
    const double phi = 0.1 + 0.2 * t + 0.01 * t * t;
    const double rho = 25.0 - 1.5 * std::sin(0.8 * t);
    return Vec2(rho * std::sin(phi), 25.0 - rho * std::cos(phi));
  };
  // Along a clothoid with a slow S-shaped lateral motion.
  const ReferencePath spiral(clothoid(80.0, 0.0, 0.1 / 80.0));
  auto along_spiral = [&spiral](double t) {
    const double s = 5.0 + 8.0 * t + 0.3 * t * t;
    const double d = 1.2 * std::sin(0.6 * t);
    return spiral.to_cartesian(FrenetPoint{s, d});
  };
  std::vector<Case> cases;
  cases.push_back({ReferencePath(arc(Vec2(0, 25), 25.0, -kPi / 2, kPi / 2, 800)), around_circle});
  cases.push_back({spiral, along_spiral});
  for (const auto& c : cases) {
    // The car's state from the analytic curve (derivatives by fine central differences).
    auto state_at = [&c](double t) {
      constexpr double h = 1e-4;
      const Vec2 p = c.pos(t);
      const Vec2 v = (c.pos(t + h) - c.pos(t - h)) / (2 * h);
      const Vec2 acc = (c.pos(t + h) - 2.0 * p + c.pos(t - h)) / (h * h);
      State st;
      st.t_s = t;
      st.x = p.x();
      st.y = p.y();
      st.yaw = std::atan2(v.y(), v.x());
      st.v = v.norm();
      st.a = v.dot(acc) / st.v;
      st.curvature = (v.x() * acc.y() - v.y() * acc.x()) / std::pow(st.v, 3);
      return st;
    };
    double worst_sdot = 0.0;
    double worst_sddot = 0.0;
    double worst_dp = 0.0;
    double worst_dpp = 0.0;
    for (double t = 0.5; t < 5.0; t += 0.25) {
      constexpr double h = 1e-2;
      const FrenetState f0 = c.path.to_frenet(state_at(t));
      const FrenetState fm = c.path.to_frenet(state_at(t - h), f0.s);
      const FrenetState fp = c.path.to_frenet(state_at(t + h), f0.s);
      const double sdot_fd = (fp.s - fm.s) / (2 * h);
      const double sddot_fd = (fp.s - 2 * f0.s + fm.s) / (h * h);
      const double dp_fd = (fp.d - fm.d) / (fp.s - fm.s);
      // d'' = d(d')/ds from the converted d' at neighbouring times
      const double dpp_fd = (fp.d_prime - fm.d_prime) / (fp.s - fm.s);
      worst_sdot = std::max(worst_sdot, std::abs(f0.s_dot - sdot_fd) / std::abs(f0.s_dot));
      worst_sddot = std::max(worst_sddot, std::abs(f0.s_ddot - sddot_fd));
      worst_dp = std::max(worst_dp, std::abs(f0.d_prime - dp_fd));
      worst_dpp = std::max(worst_dpp, std::abs(f0.d_pprime - dpp_fd));
    }
    EXPECT_LT(worst_sdot, 1e-3);
    EXPECT_LT(worst_sddot, 1e-2);
    EXPECT_LT(worst_dp, 1e-3);
    EXPECT_LT(worst_dpp, 5e-3);
    std::cout << "FD worst: s_dot rel " << worst_sdot << ", s_ddot " << worst_sddot << ", d' " << worst_dp
              << ", d'' " << worst_dpp << "\n";
  }
}

TEST(ReferencePath, HintedAndGlobalSearchAgreeOnAUTurn) {
  // A hairpin: two straight legs 6 m apart joined by a half circle; points near either leg must
  // project onto their own leg with or without a hint.
  std::vector<Vec2> pts;
  for (double x = 0; x <= 30; x += 1.0) pts.emplace_back(x, 0.0);
  for (const Vec2& p : arc(Vec2(30, 3), 3.0, -kPi / 2, kPi / 2, 60)) pts.push_back(p);
  for (double x = 30; x >= 0; x -= 1.0) pts.emplace_back(x, 6.0);
  const ReferencePath path(pts);
  const FrenetPoint a = path.to_frenet(Vec2(10.0, 1.0));
  const FrenetPoint b = path.to_frenet(Vec2(10.0, 5.0));
  EXPECT_NEAR(a.d, 1.0, 1e-6);
  EXPECT_NEAR(b.d, 1.0, 1e-6);  // heading -x: its left is -y
  EXPECT_GT(b.s, a.s + 20.0);
  const FrenetPoint bh = path.to_frenet(Vec2(10.0, 5.0), b.s - 1.0);
  EXPECT_NEAR(bh.s, b.s, 1e-9);
  EXPECT_NEAR(bh.d, b.d, 1e-9);
  // A hint far along the path still finds the minimum by descent.
  const FrenetPoint far = path.to_frenet(Vec2(20.0, -0.5), 5.0);
  EXPECT_NEAR(path.to_cartesian(far).x(), 20.0, 1e-6);
}
