// Benchmarks of uap_core's hot paths: Frenet projection, broadphase collision, drivable-area checks.
// CI runs them with --benchmark_min_time=0.001 only to keep them compiling and running.
#include "uap_core/collision.hpp"
#include "uap_core/occupancy.hpp"
#include "uap_core/reference_path.hpp"

#include "../test/intersection_fixture.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>

using namespace uap::core;

namespace {

std::vector<Vec2> clothoid_polyline() {
  std::vector<Vec2> p{{0.0, 0.0}};
  double x = 0.0;
  double y = 0.0;
  double th = 0.0;
  for (int i = 1; i <= 1500; ++i) {  // 150 m, curvature 0 -> 0.1 1/m
    const double s = 0.1 * i;
    th += (0.1 * s / 150.0) * 0.1;
    x += std::cos(th) * 0.1;
    y += std::sin(th) * 0.1;
    if (i % 5 == 0) p.emplace_back(x, y);
  }
  return p;
}

std::vector<OrientedBox> random_boxes(int n, double extent, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(0.0, extent);
  std::uniform_real_distribution<double> yaw(-std::numbers::pi, std::numbers::pi);
  std::vector<OrientedBox> out;
  for (int i = 0; i < n; ++i) out.push_back({Vec2(pos(rng), pos(rng)), yaw(rng), 4.5, 1.8});
  return out;
}

void BM_ToFrenetWarmStart(benchmark::State& state) {
  const ReferencePath path(clothoid_polyline());
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> us(5.0, path.length() - 5.0);
  std::uniform_real_distribution<double> ud(-3.0, 3.0);
  std::vector<std::pair<Vec2, double>> queries;  // point, hint (last cycle's s: 1 m behind)
  for (int i = 0; i < 1024; ++i) {
    const FrenetPoint f{us(rng), ud(rng)};
    queries.emplace_back(path.to_cartesian(f), f.s - 1.0);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& [p, hint] = queries[i++ & 1023];
    benchmark::DoNotOptimize(path.to_frenet(p, hint));
  }
}
BENCHMARK(BM_ToFrenetWarmStart);

void BM_ToFrenetGlobal(benchmark::State& state) {
  const ReferencePath path(clothoid_polyline());
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> us(5.0, path.length() - 5.0);
  std::vector<Vec2> queries;
  for (int i = 0; i < 1024; ++i) queries.push_back(path.to_cartesian(FrenetPoint{us(rng), 1.0}));
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(path.to_frenet(queries[i++ & 1023]));
}
BENCHMARK(BM_ToFrenetGlobal);

void BM_BroadphaseCollides50(benchmark::State& state) {
  const auto boxes = random_boxes(50, 100.0, 3);
  std::vector<int> ids(50);
  for (int i = 0; i < 50; ++i) ids[static_cast<std::size_t>(i)] = i;
  ObstacleBroadphase bp;
  bp.set_obstacles(ids, boxes);
  const auto ego = random_boxes(256, 100.0, 4);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(bp.collides(ego[i++ & 255]));
}
BENCHMARK(BM_BroadphaseCollides50);

void BM_BoxesOverlap(benchmark::State& state) {
  const auto a = random_boxes(256, 8.0, 5);
  const auto b = random_boxes(256, 8.0, 6);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 255;
    benchmark::DoNotOptimize(boxes_overlap(a[k], b[k]));
  }
}
BENCHMARK(BM_BoxesOverlap);

std::vector<OrientedBox> footprints_on_intersection() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> along(-35.0, 35.0);
  std::uniform_real_distribution<double> across(-4.0, 4.0);
  std::uniform_real_distribution<double> yaw(-0.3, 0.3);
  std::vector<OrientedBox> out;
  for (int i = 0; i < 256; ++i) {
    const bool horizontal = (i % 2) == 0;
    const Vec2 c = horizontal ? Vec2(along(rng), across(rng)) : Vec2(across(rng), along(rng));
    out.push_back({c, yaw(rng) + (horizontal ? 0.0 : std::numbers::pi / 2), 4.5, 1.8});
  }
  return out;
}

void BM_DrivableContainsFast(benchmark::State& state) {
  const DrivableArea area(testing::polygons_of(testing::four_way_intersection_bounds()));
  const auto boxes = footprints_on_intersection();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(area.contains(boxes[i++ & 255]));
}
BENCHMARK(BM_DrivableContainsFast);

void BM_DrivableContainsExact(benchmark::State& state) {
  const DrivableArea area(testing::polygons_of(testing::four_way_intersection_bounds()));
  std::vector<Polygon2> polys;
  for (const auto& b : footprints_on_intersection()) polys.push_back(b.polygon());
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(area.contains_exact(polys[i++ & 255]));
}
BENCHMARK(BM_DrivableContainsExact)->Unit(benchmark::kMicrosecond);

void BM_DrivableAreaBuildIntersection(benchmark::State& state) {
  const auto polys = testing::polygons_of(testing::four_way_intersection_bounds());
  for (auto _ : state) {
    DrivableArea area(polys);
    benchmark::DoNotOptimize(area.area());
  }
}
BENCHMARK(BM_DrivableAreaBuildIntersection)->Unit(benchmark::kMillisecond);

void BM_DrivableAreaBuildLargeMap(benchmark::State& state) {
  const auto polys = testing::large_map_polygons();  // 360 lanelets x 50 points per bound
  for (auto _ : state) {
    DrivableArea area(polys);
    benchmark::DoNotOptimize(area.area());
  }
  state.counters["lanelets"] = static_cast<double>(polys.size());
}
BENCHMARK(BM_DrivableAreaBuildLargeMap)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
