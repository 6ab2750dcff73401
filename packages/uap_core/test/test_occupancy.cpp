// Tests of occupancy.hpp: lanelet polygons, union, containment (fast vs exact), intersections.
#include "uap_core/occupancy.hpp"

#include "intersection_fixture.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

using namespace uap::core;
using namespace uap::core::testing;

namespace {
Polygon2 square(double x0, double y0, double side) {
  return {{x0, y0}, {x0 + side, y0}, {x0 + side, y0 + side}, {x0, y0 + side}};
}
}  // namespace

TEST(LaneletPolygon, CounterClockwiseWithEqualHalves) {
  const std::vector<Vec2> left{{0, 1}, {5, 1}, {10, 1}};
  const std::vector<Vec2> right{{0, -1}, {10, -1}};
  const Polygon2 p = lanelet_polygon(left, right);
  ASSERT_EQ(p.size(), 6u);
  EXPECT_NEAR(signed_area(p), 20.0, 1e-12);
  // vertex i faces vertex n-1-i
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(p[i].x(), p[5 - i].x(), 1e-12);
}

TEST(LaneletPolygon, ThrowsOnShortBounds) {
  EXPECT_THROW((void)lanelet_polygon({{0, 0}}, {{0, 1}, {1, 1}}), std::invalid_argument);
  EXPECT_THROW((void)lanelet_polygon({{0, 0}, {1, 0}}, {}), std::invalid_argument);
}

TEST(DrivableArea, UnionOfTwoOverlappingSquares) {
  const DrivableArea area({square(0, 0, 2), square(1, 1, 2)});
  EXPECT_NEAR(area.area(), 4.0 + 4.0 - 1.0, 1e-9);
  ASSERT_EQ(area.regions().size(), 1u);
  EXPECT_TRUE(area.regions()[0].holes.empty());
  EXPECT_TRUE(area.contains(Vec2(0.5, 0.5)));
  EXPECT_TRUE(area.contains(Vec2(2.5, 2.5)));
  EXPECT_FALSE(area.contains(Vec2(2.5, 0.5)));
  EXPECT_TRUE(area.contains(Vec2(2.0, 0.5)));  // on the boundary
  EXPECT_FALSE(area.contains(Vec2(-1.0, 0.5)));
}

TEST(DrivableArea, EmptyAreaContainsNothing) {
  const DrivableArea area;
  EXPECT_TRUE(area.empty());
  EXPECT_DOUBLE_EQ(area.area(), 0.0);
  EXPECT_FALSE(area.contains(Vec2(0, 0)));
  EXPECT_FALSE(area.contains(OrientedBox{Vec2(0, 0), 0.0, 1.0, 1.0}));
}

TEST(DrivableArea, HoleIsOutside) {
  // A ring of four lanelets around a 10 x 10 block.
  const DrivableArea area({lanelet_polygon({{0, 4}, {20, 4}}, {{0, 0}, {20, 0}}),
                           lanelet_polygon({{0, 20}, {20, 20}}, {{0, 16}, {20, 16}}),
                           lanelet_polygon({{0, 0}, {0, 20}}, {{4, 0}, {4, 20}}),
                           lanelet_polygon({{16, 0}, {16, 20}}, {{20, 0}, {20, 20}})});
  EXPECT_NEAR(area.area(), 400.0 - 144.0, 1e-9);
  ASSERT_EQ(area.regions().size(), 1u);
  EXPECT_EQ(area.regions()[0].holes.size(), 1u);
  EXPECT_FALSE(area.contains(Vec2(10, 10)));
  EXPECT_TRUE(area.contains(Vec2(2, 10)));
  // A box over the hole has every corner on the road but is not inside.
  const OrientedBox over_hole{Vec2(10, 10), 0.0, 15.0, 15.0};
  EXPECT_FALSE(area.contains(over_hole));
  EXPECT_FALSE(area.contains_exact(over_hole.polygon()));
  const OrientedBox on_road{Vec2(10, 2), 0.0, 4.5, 1.8};
  EXPECT_TRUE(area.contains(on_road));
  EXPECT_TRUE(area.contains_exact(on_road.polygon()));
}

TEST(DrivableArea, FootprintInsideAndOutside) {
  const DrivableArea area(polygons_of(four_way_intersection_bounds()));
  const OrientedBox in_lane{Vec2(20.0, -1.75), 0.0, 4.5, 1.8};
  const OrientedBox across_edge{Vec2(20.0, -3.0), 0.0, 4.5, 1.8};
  const OrientedBox off_road{Vec2(20.0, 20.0), 0.3, 4.5, 1.8};
  const OrientedBox turning{Vec2(3.3, 3.3), -std::numbers::pi / 4, 4.5, 1.8};  // in the right-turn fillet
  EXPECT_TRUE(area.contains(in_lane));
  EXPECT_FALSE(area.contains(across_edge));
  EXPECT_FALSE(area.contains(off_road));
  EXPECT_TRUE(area.contains(turning));
  EXPECT_TRUE(area.contains_exact(in_lane.polygon()));
  EXPECT_FALSE(area.contains_exact(across_edge.polygon()));
  EXPECT_FALSE(area.contains_exact(off_road.polygon()));
  EXPECT_TRUE(area.contains_exact(turning.polygon()));
  // Area: two roads crossing (80 x 7 each, minus the shared 7 x 7) plus four fillets, each the
  // quarter annulus minus what overlaps the roads, bounded by the corner square 3.5 x 3.5.
  const double roads = 2 * 80.0 * 7.0 - 49.0;
  EXPECT_GT(area.area(), roads);
  EXPECT_LT(area.area(), roads + 4 * 3.5 * 3.5);
}

TEST(DrivableArea, FastContainsAgreesWithExactOnRandomFootprints) {
  const DrivableArea area(polygons_of(four_way_intersection_bounds()));
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> along(-38.0, 38.0);
  std::uniform_real_distribution<double> across(-6.0, 6.0);
  std::uniform_real_distribution<double> anywhere(-15.0, 15.0);
  std::uniform_real_distribution<double> yaw(-std::numbers::pi, std::numbers::pi);
  std::uniform_real_distribution<double> len(1.0, 6.0);
  std::uniform_real_distribution<double> wid(0.5, 2.5);
  int inside = 0;
  int outside = 0;
  for (int i = 0; i < 3000; ++i) {
    Vec2 c;
    switch (i % 3) {
      case 0: c = Vec2(along(rng), across(rng)); break;   // near the horizontal road
      case 1: c = Vec2(across(rng), along(rng)); break;   // near the vertical road
      default: c = Vec2(anywhere(rng), anywhere(rng));    // around the crossing and the fillets
    }
    const OrientedBox b{c, yaw(rng), len(rng), wid(rng)};
    const bool fast = area.contains(b);
    const bool exact = area.contains_exact(b.polygon());
    ASSERT_EQ(fast, exact) << "box at (" << c.x() << ", " << c.y() << ") yaw " << b.yaw << " size " << b.length
                           << " x " << b.width;
    (fast ? inside : outside)++;
  }
  // Both answers must be well represented, or the comparison says little.
  EXPECT_GT(inside, 300);
  EXPECT_GT(outside, 300);
}

TEST(DrivableArea, SurvivesDegenerateAndSelfIntersectingLanelets) {
  std::vector<Polygon2> polys;
  // Zero-width start (both bounds begin at the same point) and a duplicate point.
  polys.push_back(lanelet_polygon({{0, 0}, {5, 2}, {5, 2}, {10, 2}}, {{0, 0}, {5, -2}, {10, -2}, {10, -2}}));
  // Bounds that cross each other in the middle (a bow-tie).
  polys.push_back(lanelet_polygon({{10, 2}, {15, -2}, {20, -2}}, {{10, -2}, {15, 2}, {20, 2}}));
  // A spike: the left bound doubles back on itself.
  polys.push_back(lanelet_polygon({{20, 2}, {25, 2}, {22, 2}, {30, 2}}, {{20, -2}, {25, -2}, {27, -2}, {30, -2}}));
  // Everything collapsed to a line.
  polys.push_back(lanelet_polygon({{30, 0}, {40, 0}}, {{30, 0}, {40, 0}}));
  // An odd-count self-intersecting polygon (not from lanelet_polygon).
  polys.push_back({{40, 0}, {45, 5}, {45, 0}, {40, 5}, {42, 7}});
  std::unique_ptr<DrivableArea> area;
  ASSERT_NO_THROW(area = std::make_unique<DrivableArea>(polys));
  EXPECT_FALSE(area->empty());
  EXPECT_GT(area->area(), 20.0);
  EXPECT_TRUE(area->contains(Vec2(7.0, 0.0)));
  EXPECT_TRUE(area->contains(Vec2(11.0, 0.5)));  // in the left half of the split bow-tie
  EXPECT_FALSE(area->contains(Vec2(12.0, 3.0)));
}

TEST(DrivableArea, LargeMapIsBuiltQuickly) {
  const auto polys = large_map_polygons();
  ASSERT_GE(polys.size(), 360u);
  const auto t0 = std::chrono::steady_clock::now();
  const DrivableArea area(polys);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  RecordProperty("build_seconds", std::to_string(secs));
  std::cout << "large map (" << polys.size() << " lanelets): " << secs << " s\n";
  EXPECT_FALSE(area.empty());
  // 8 roads of 3 lanes x 3.5 m over 900 m of x, the sinusoid stretching each lane's length.
  EXPECT_GT(area.area(), 8 * 3 * 3.5 * 900.0 * 0.99);
  EXPECT_EQ(area.regions().size(), 8u);
  // Generous: this is a sanity bound on a shared 2-core machine, not a timing test.
  EXPECT_LT(secs, 20.0);
}

TEST(PolygonOps, IntersectionArea) {
  EXPECT_NEAR(intersection_area(square(0, 0, 2), square(1, 1, 2)), 1.0, 1e-12);
  EXPECT_NEAR(intersection_area(square(0, 0, 2), square(5, 5, 1)), 0.0, 1e-12);
  EXPECT_NEAR(intersection_area(square(0, 0, 4), square(1, 1, 1)), 1.0, 1e-12);  // containment
  // Orientation does not matter.
  Polygon2 cw = square(1, 1, 2);
  std::reverse(cw.begin(), cw.end());
  EXPECT_NEAR(intersection_area(square(0, 0, 2), cw), 1.0, 1e-12);
  // Rotated boxes: a square rotated by 45 degrees over an axis-aligned one of the same centre.
  const OrientedBox a{Vec2(0, 0), 0.0, 2.0, 2.0};
  const OrientedBox b{Vec2(0, 0), std::numbers::pi / 4, 2.0, 2.0};
  // The octagon: square area minus four corner triangles of legs (2 - sqrt 2).
  const double leg = 2.0 - std::sqrt(2.0);
  EXPECT_NEAR(intersection_area(a.polygon(), b.polygon()), 4.0 - 4 * 0.5 * leg * leg, 1e-9);
  EXPECT_THROW((void)intersection_area({{0, 0}, {1, 1}, {1, 0}, {0, 1}}, square(0, 0, 1)), std::invalid_argument);
}

TEST(PolygonOps, IntersectIncludesTouching) {
  EXPECT_TRUE(polygons_intersect(square(0, 0, 2), square(1, 1, 2)));
  EXPECT_TRUE(polygons_intersect(square(0, 0, 2), square(2, 0, 2)));  // shared edge
  EXPECT_TRUE(polygons_intersect(square(0, 0, 2), square(2, 2, 1)));  // shared corner
  EXPECT_TRUE(polygons_intersect(square(0, 0, 4), square(1, 1, 1)));  // containment
  EXPECT_TRUE(polygons_intersect(square(1, 1, 1), square(0, 0, 4)));
  EXPECT_FALSE(polygons_intersect(square(0, 0, 2), square(2.001, 0, 2)));
}
