// Tests of geometry.hpp and vehicle.hpp: boxes, angles, areas, CommonRoad vehicle parameters.
#include "uap_core/enum_names.hpp"
#include "uap_core/geometry.hpp"
#include "uap_core/vehicle.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

using namespace uap::core;

TEST(OrientedBox, CornersAreCounterClockwiseAndSpanTheBox) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int i = 0; i < 100; ++i) {
    const OrientedBox b{Vec2(u(rng), u(rng)), u(rng), 1.0 + std::abs(u(rng)), 0.5 + std::abs(u(rng)) / 4};
    const auto c = b.corners();
    EXPECT_NEAR(signed_area(b.polygon()), b.length * b.width, 1e-9);
    // rear-right, front-right, front-left, rear-left
    EXPECT_NEAR((c[1] - c[0]).norm(), b.length, 1e-9);
    EXPECT_NEAR((c[2] - c[1]).norm(), b.width, 1e-9);
    EXPECT_NEAR((c[1] - c[0]).normalized().dot(b.heading()), 1.0, 1e-9);
    const Vec2 mid = (c[0] + c[1] + c[2] + c[3]) / 4.0;
    EXPECT_NEAR((mid - b.center).norm(), 0.0, 1e-9);
    // the front-left corner is to the left of the heading
    const Vec2 r = c[2] - b.center;
    EXPECT_GT(b.heading().x() * r.y() - b.heading().y() * r.x(), 0.0);
  }
}

TEST(Footprint, PlacesTheBoxAtTheState) {
  State s;
  s.x = 3.0;
  s.y = -2.0;
  s.yaw = 0.5;
  const OrientedBox b = footprint(s, 4.5, 1.8);
  EXPECT_EQ(b.center, Vec2(3.0, -2.0));
  EXPECT_DOUBLE_EQ(b.yaw, 0.5);
  EXPECT_DOUBLE_EQ(b.length, 4.5);
  EXPECT_DOUBLE_EQ(b.width, 1.8);
}

TEST(WrapAngle, MapsIntoHalfOpenInterval) {
  constexpr double pi = std::numbers::pi;
  EXPECT_DOUBLE_EQ(wrap_angle(pi), pi);
  EXPECT_NEAR(wrap_angle(-pi), pi, 1e-12);
  EXPECT_NEAR(wrap_angle(3.0 * pi), pi, 1e-9);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  for (int i = 0; i < 1000; ++i) {
    const double a = u(rng);
    const double w = wrap_angle(a);
    EXPECT_GT(w, -pi);
    EXPECT_LE(w, pi);
    EXPECT_NEAR(std::sin(w), std::sin(a), 1e-9);
    EXPECT_NEAR(std::cos(w), std::cos(a), 1e-9);
  }
}

TEST(SignedArea, SignFollowsOrientation) {
  Polygon2 sq{{0, 0}, {2, 0}, {2, 3}, {0, 3}};
  EXPECT_DOUBLE_EQ(signed_area(sq), 6.0);
  std::reverse(sq.begin(), sq.end());
  EXPECT_DOUBLE_EQ(signed_area(sq), -6.0);
  EXPECT_DOUBLE_EQ(signed_area(Polygon2{{0, 0}, {1, 1}}), 0.0);
}

// The one point-in-polygon test of the code base (goal areas, lanelet lookups, goal shapes).
TEST(PointInRing, EvenOddWithTheBoundaryInside) {
  const Polygon2 l_shape{{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 3}, {0, 3}};  // concave, either orientation
  for (const Polygon2& ring : {l_shape, Polygon2(l_shape.rbegin(), l_shape.rend())}) {
    EXPECT_TRUE(point_in_ring(ring, Vec2(0.5, 2.5)));
    EXPECT_TRUE(point_in_ring(ring, Vec2(3.5, 0.5)));
    EXPECT_FALSE(point_in_ring(ring, Vec2(2.0, 2.0)));  // in the notch
    EXPECT_TRUE(point_in_ring(ring, Vec2(2.0, 1.0)));   // on the notch's edge
    EXPECT_TRUE(point_in_ring(ring, Vec2(4.0, 0.0)));   // on a corner
    EXPECT_FALSE(point_in_ring(ring, Vec2(4.0 + 1e-6, 0.5)));
  }
  EXPECT_FALSE(point_in_ring(Polygon2{{0, 0}, {1, 1}}, Vec2(0.5, 0.5)));
  EXPECT_NEAR(segment_distance(Vec2(0, 0), Vec2(2, 0), Vec2(1, 1)), 1.0, 1e-12);
  EXPECT_NEAR(segment_distance(Vec2(0, 0), Vec2(2, 0), Vec2(3, 0)), 1.0, 1e-12);
  EXPECT_NEAR(segment_distance(Vec2(1, 1), Vec2(1, 1), Vec2(1, 3)), 2.0, 1e-12);
}

TEST(Vehicle, EmergencyBrakingStopsAlongTheHeldCurvature) {
  const VehicleParameters bmw = commonroad_vehicle(2);
  State ego;
  ego.t_s = 2.0;
  ego.v = 11.5;  // one second to stop at a_max 11.5
  ego.curvature = 0.02;
  const Trajectory t = emergency_braking(ego, bmw, 30, 0.1);
  ASSERT_EQ(t.states.size(), 31U);
  EXPECT_DOUBLE_EQ(t.states.front().v, 11.5);
  EXPECT_NEAR(t.states[5].v, 11.5 - 11.5 * 0.5, 1e-9);
  EXPECT_NEAR(t.states[5].a, -11.5, 1e-9);
  EXPECT_NEAR(t.states[10].v, 0.0, 1e-9);
  EXPECT_NEAR(t.states.back().t_s, 5.0, 1e-9);
  // stopping distance v^2 / 2a = 5.75 m along an arc of curvature 0.02: heading 0.115 rad on
  const State& end = t.states.back();
  EXPECT_NEAR(end.yaw, 0.02 * 5.75, 1e-9);
  EXPECT_NEAR(std::hypot(end.x, end.y), 5.75, 0.05);
  EXPECT_EQ(end.v, 0.0);
  EXPECT_EQ(end.a, 0.0);
  EXPECT_EQ(end.x, t.states[20].x);  // standing
}

TEST(Vehicle, CommonRoadTypes) {
  const auto ford = commonroad_vehicle(1);
  const auto bmw = commonroad_vehicle(2);
  const auto vw = commonroad_vehicle(3);
  EXPECT_DOUBLE_EQ(ford.length_m, 4.298);
  EXPECT_DOUBLE_EQ(ford.v_switch_mps, 4.755);
  EXPECT_DOUBLE_EQ(bmw.wheelbase_m(), 1.156 + 1.423);
  EXPECT_DOUBLE_EQ(vw.mass_kg, 1478.9);
  EXPECT_DOUBLE_EQ(vw.v_min_mps, -11.2);
  // The default-constructed parameters are the BMW 320i.
  const VehicleParameters def;
  EXPECT_EQ(def.name, bmw.name);
  EXPECT_DOUBLE_EQ(def.max_steer_rad, bmw.max_steer_rad);
  EXPECT_THROW((void)commonroad_vehicle(0), std::invalid_argument);
  EXPECT_THROW((void)commonroad_vehicle(4), std::invalid_argument);
}

TEST(Vehicle, LimitsFollowTheSwitchingSpeedRule) {
  const auto bmw = commonroad_vehicle(2);
  EXPECT_NEAR(bmw.max_curvature(), std::tan(1.066) / 2.579, 1e-12);
  EXPECT_DOUBLE_EQ(bmw.max_acceleration(0.0), 11.5);
  EXPECT_DOUBLE_EQ(bmw.max_acceleration(bmw.v_switch_mps), 11.5);
  EXPECT_NEAR(bmw.max_acceleration(2.0 * bmw.v_switch_mps), 11.5 / 2.0, 1e-12);
  // Decreasing above the switching speed.
  EXPECT_LT(bmw.max_acceleration(30.0), bmw.max_acceleration(20.0));
}

namespace {

TEST(ResamplePolyline, EqualArcLengthFractionsWithExactEnds) {
  using uap::core::Vec2;
  // An L: 3 m along x, then 1 m up (4 m); 5 points are 1 m apart along it.
  const std::vector<Vec2> l{{0, 0}, {3, 0}, {3, 1}};
  const auto r = uap::core::resample_polyline(l, 5);
  ASSERT_EQ(r.size(), 5u);
  EXPECT_EQ(r.front(), l.front());
  EXPECT_EQ(r.back(), l.back());
  EXPECT_NEAR((r[1] - Vec2(1, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((r[3] - Vec2(3, 0)).norm(), 0.0, 1e-12);
  // zero length: copies of the point
  const auto z = uap::core::resample_polyline({{2, 2}, {2, 2}}, 3);
  for (const auto& p : z) EXPECT_EQ(p, Vec2(2, 2));
  EXPECT_THROW((void)uap::core::resample_polyline({{0, 0}}, 3), std::invalid_argument);
  EXPECT_THROW((void)uap::core::resample_polyline(l, 1), std::invalid_argument);
}

}  // namespace

namespace {

enum class Colour { red, green, blue };
constexpr uap::core::EnumName<Colour> kColours[] = {{Colour::red, "red"}, {Colour::green, "green"}};

TEST(EnumNames, OneTableForPrintingAndParsing) {
  EXPECT_EQ(uap::core::enum_name(kColours, Colour::green, "?"), "green");
  EXPECT_EQ(uap::core::enum_name(kColours, Colour::blue, "?"), "?");
  EXPECT_EQ(uap::core::enum_from_name(kColours, "red"), Colour::red);
  EXPECT_FALSE(uap::core::enum_from_name(kColours, "blue").has_value());
  EXPECT_EQ(uap::core::enum_names_list(kColours), "red, green");
}

}  // namespace
