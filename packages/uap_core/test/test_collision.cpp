// Tests of collision.hpp: FCL box overlap against CGAL polygons, broadphase against brute force,
// and the allocation-free hot path.
#include "uap_core/collision.hpp"

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <numbers>
#include <random>

#pragma GCC diagnostic ignored "-Wmismatched-new-delete"  // malloc/free-backed replacement below
// Counts heap allocations so the test can assert that collides() makes none.
namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace uap::core;

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using CgalPolygon = CGAL::Polygon_2<K>;

CgalPolygon cgal_box(const OrientedBox& b, double grow) {
  OrientedBox g = b;
  g.length += 2.0 * grow;
  g.width += 2.0 * grow;
  CgalPolygon p;
  for (const Vec2& c : g.corners()) p.push_back(K::Point_2(c.x(), c.y()));
  return p;
}

OrientedBox random_box(std::mt19937& rng, double extent) {
  std::uniform_real_distribution<double> pos(0.0, extent);
  std::uniform_real_distribution<double> yaw(-std::numbers::pi, std::numbers::pi);
  std::uniform_real_distribution<double> size(0.3, 5.0);
  return {Vec2(pos(rng), pos(rng)), yaw(rng), size(rng), size(rng) * 0.6};
}

}  // namespace

TEST(BoxesOverlap, Basics) {
  const OrientedBox a{Vec2(0, 0), 0.0, 4.0, 2.0};
  EXPECT_TRUE(boxes_overlap(a, OrientedBox{Vec2(3.0, 0), 0.0, 4.0, 2.0}));
  EXPECT_FALSE(boxes_overlap(a, OrientedBox{Vec2(4.5, 0), 0.0, 4.0, 2.0}));
  // Rotated: a diamond whose corner reaches into the box.
  EXPECT_TRUE(boxes_overlap(a, OrientedBox{Vec2(2.0 + 0.6, 0), std::numbers::pi / 4, 1.0, 1.0}));
  EXPECT_FALSE(boxes_overlap(a, OrientedBox{Vec2(2.0 + 0.8, 0), std::numbers::pi / 4, 1.0, 1.0}));
  // Containment.
  EXPECT_TRUE(boxes_overlap(a, OrientedBox{Vec2(0.1, 0.1), 0.3, 0.5, 0.5}));
}

// FCL and the separating-axis test against CGAL's exact answer. Pairs within 1e-6 m of touching
// are ambiguous in floating point (FCL's box-box test works with tolerances) and are skipped: a
// pair counts only when the answer is the same for both boxes shrunk and both grown by 1e-6 m.
TEST(BoxesOverlap, AgreesWithCgalOnRandomPairs) {
  constexpr double kMargin = 1e-6;
  std::mt19937 rng(7);
  int compared = 0;
  int overlapping = 0;
  for (int i = 0; i < 10000; ++i) {
    const OrientedBox a = random_box(rng, 6.0);
    const OrientedBox b = random_box(rng, 6.0);
    const bool shrunk = CGAL::do_intersect(cgal_box(a, -kMargin), cgal_box(b, -kMargin));
    const bool grown = CGAL::do_intersect(cgal_box(a, kMargin), cgal_box(b, kMargin));
    if (shrunk != grown) continue;
    ++compared;
    overlapping += shrunk ? 1 : 0;
    ASSERT_EQ(boxes_overlap(a, b), shrunk) << "pair " << i;
    // the inline separating-axis test of the hot paths agrees with both
    ASSERT_EQ(boxes_overlap(BoxFrame::of(a), BoxFrame::of(b)), shrunk) << "pair " << i;
  }
  EXPECT_GT(compared, 9900);
  EXPECT_GT(overlapping, 2000);
  EXPECT_LT(overlapping, compared - 2000);
}

TEST(Collision, SeparatingAxisMarginGrowsBothBoxes) {
  const OrientedBox a{Vec2(0, 0), 0.0, 4.0, 2.0};
  const OrientedBox b{Vec2(4.1, 0), 0.0, 4.0, 2.0};  // 0.1 m gap
  EXPECT_FALSE(boxes_overlap(BoxFrame::of(a), BoxFrame::of(b)));
  EXPECT_FALSE(boxes_overlap(BoxFrame::of(a, 0.04), BoxFrame::of(b, 0.04)));  // 0.02 m left
  EXPECT_TRUE(boxes_overlap(BoxFrame::of(a, 0.06), BoxFrame::of(b, 0.06)));
  // rotated by 90 degrees: the long side now points along y
  const OrientedBox c{Vec2(3.1, 0), std::numbers::pi / 2, 4.0, 2.0};  // half width 1 along x: gap 0.1
  EXPECT_FALSE(boxes_overlap(BoxFrame::of(a), BoxFrame::of(c)));
  EXPECT_TRUE(boxes_overlap(BoxFrame::of(a, 0.06), BoxFrame::of(c, 0.06)));
}

TEST(Collision, ConvexPolygonsOverlapWithinTheTolerance) {
  const std::vector<Vec2> sq{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const std::vector<Vec2> right{{1.0, 0}, {2, 0}, {2, 1}, {1.0, 1}};      // touching along x = 1
  const std::vector<Vec2> gap{{1.01, 0}, {2, 0}, {2, 1}, {1.01, 1}};      // 1 cm away
  const std::vector<Vec2> diamond{{0.9, 1.6}, {1.6, 0.9}, {2.3, 1.6}, {1.6, 2.3}};  // beyond the corner
  EXPECT_TRUE(convex_polygons_overlap(sq, right, 1e-6));
  EXPECT_FALSE(convex_polygons_overlap(sq, gap, 1e-6));
  EXPECT_TRUE(convex_polygons_overlap(sq, gap, 0.02));
  EXPECT_FALSE(convex_polygons_overlap(sq, diamond, 1e-6));  // separated by the diamond's edge normal only
  const std::vector<Vec2> cw{{0, 1}, {1, 1}, {1, 0}, {0, 0}};  // either orientation
  EXPECT_TRUE(convex_polygons_overlap(cw, right, 1e-6));
}

TEST(ObstacleBroadphase, MatchesBruteForce) {
  std::mt19937 rng(11);
  ObstacleBroadphase bp;
  for (int round = 0; round < 5; ++round) {
    std::vector<int> ids;
    std::vector<OrientedBox> boxes;
    const int n = 10 + 20 * round;
    for (int i = 0; i < n; ++i) {
      ids.push_back(1000 + 3 * i);
      boxes.push_back(random_box(rng, 60.0));
    }
    bp.set_obstacles(ids, boxes);
    EXPECT_EQ(bp.size(), static_cast<std::size_t>(n));
    int hits = 0;
    for (int q = 0; q < 400; ++q) {
      const OrientedBox query = random_box(rng, 60.0);
      std::vector<int> expected;
      for (int i = 0; i < n; ++i) {
        if (boxes_overlap(query, boxes[static_cast<std::size_t>(i)])) expected.push_back(ids[static_cast<std::size_t>(i)]);
      }
      EXPECT_EQ(bp.colliding_ids(query), expected);
      EXPECT_EQ(bp.collides(query), !expected.empty());
      hits += expected.empty() ? 0 : 1;
    }
    EXPECT_GT(hits, 10);
  }
  bp.set_obstacles({}, {});
  EXPECT_EQ(bp.size(), 0u);
  EXPECT_FALSE(bp.collides(OrientedBox{Vec2(0, 0), 0.0, 1.0, 1.0}));
  EXPECT_THROW(bp.set_obstacles({1, 2}, {OrientedBox{}}), std::invalid_argument);
}

TEST(ObstacleBroadphase, CollidesIsAllocationFreeAfterFirstCall) {
  std::mt19937 rng(5);
  std::vector<int> ids;
  std::vector<OrientedBox> boxes;
  for (int i = 0; i < 50; ++i) {
    ids.push_back(i);
    boxes.push_back(random_box(rng, 40.0));
  }
  ObstacleBroadphase bp;
  bp.set_obstacles(ids, boxes);
  std::vector<OrientedBox> queries;
  for (int i = 0; i < 200; ++i) queries.push_back(random_box(rng, 40.0));
  int hits = 0;
  for (const auto& q : queries) hits += bp.collides(q) ? 1 : 0;  // warm-up
  const long before = g_allocations.load();
  int hits2 = 0;
  for (const auto& q : queries) hits2 += bp.collides(q) ? 1 : 0;
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_EQ(hits, hits2);
  EXPECT_GT(hits, 0);
}
