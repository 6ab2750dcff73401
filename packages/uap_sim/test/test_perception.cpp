// Perception limits: occlusion (a truck hides a car), sensor range, noise with the configured σ,
// gaps in the observed history, presets.
#include "uap_sim/config_paths.hpp"
#include "uap_sim/perception.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace uap;

sim::WorldObstacle obstacle(int id, double x, double y, double length, double width,
                            core::ObstacleType type = core::ObstacleType::car) {
  sim::WorldObstacle w;
  w.id = id;
  w.type = type;
  w.state.x = x;
  w.state.y = y;
  w.length_m = length;
  w.width_m = width;
  return w;
}

sim::PerceptionConfig occluding() {
  sim::PerceptionConfig c;
  c.name = "occlusion";
  c.occlusion = true;
  c.sensor_range_m = 80.0;
  return c;
}

TEST(Perception, TruckHidesCarBehindIt) {
  core::State ego;  // at the origin, heading +x
  // A 12 m x 2.5 m truck 20 m ahead in the same lane, a car 15 m behind it.
  const std::vector<sim::WorldObstacle> world = {obstacle(1, 20.0, 0.0, 12.0, 2.5, core::ObstacleType::truck),
                                                 obstacle(2, 38.0, 0.0, 4.5, 1.8)};
  sim::Perception p(occluding());
  const auto seen = p.observe(0, ego, world);
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].id, 1);
  // Without occlusion both are seen.
  sim::Perception ideal(sim::PerceptionConfig{});
  EXPECT_EQ(ideal.observe(0, ego, world).size(), 2u);
}

TEST(Perception, CarBesideTheTruckIsSeen) {
  core::State ego;
  const std::vector<sim::WorldObstacle> world = {obstacle(1, 20.0, 0.0, 12.0, 2.5, core::ObstacleType::truck),
                                                 obstacle(2, 38.0, 3.5, 4.5, 1.8)};
  sim::Perception p(occluding());
  EXPECT_EQ(p.observe(0, ego, world).size(), 2u);
}

TEST(Perception, SensorRange) {
  core::State ego;
  const std::vector<sim::WorldObstacle> world = {obstacle(1, 79.0, 3.5, 4.5, 1.8), obstacle(2, 81.0, 3.5, 4.5, 1.8)};
  sim::Perception p(occluding());
  const auto seen = p.observe(0, ego, world);
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].id, 1);
}

TEST(Perception, HistoryHasGapsWhereTheObstacleWasHidden) {
  core::State ego;
  sim::Perception p(occluding());
  const auto car = obstacle(2, 38.0, 0.0, 4.5, 1.8);
  const auto truck = obstacle(1, 20.0, 0.0, 12.0, 2.5);
  (void)p.observe(0, ego, {car});           // seen
  (void)p.observe(1, ego, {truck, car});    // hidden
  (void)p.observe(2, ego, {truck, car});    // hidden
  const auto seen = p.observe(3, ego, {car});  // seen again
  ASSERT_EQ(seen.size(), 1u);
  const auto& h = seen[0].history;
  ASSERT_EQ(h.size(), 4u);
  EXPECT_TRUE(h[0].observed);
  EXPECT_FALSE(h[1].observed);
  EXPECT_FALSE(h[2].observed);
  EXPECT_TRUE(h[3].observed);
  EXPECT_EQ(h[3].step, 3);
}

TEST(Perception, HistoryIsTrimmedToItsLength) {
  sim::PerceptionConfig c;
  c.history_steps = 30;
  sim::Perception p(c);
  core::State ego;
  std::vector<core::ObservedObstacle> seen;
  for (int k = 0; k < 50; ++k) seen = p.observe(k, ego, {obstacle(3, 10.0 + k, 0.0, 4.5, 1.8)});
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].history.size(), 30u);
  EXPECT_EQ(seen[0].history.front().step, 20);
}

TEST(Perception, NoiseHasTheConfiguredSigma) {
  for (const double sigma : {0.01, 0.1, 0.2}) {
    sim::PerceptionConfig c;
    c.noise_sigma_m = sigma;
    c.seed = 42;
    sim::Perception p(c);
    core::State ego;
    const int n = 20000;
    double sx = 0, sxx = 0, sy = 0, syy = 0;
    for (int k = 0; k < n; ++k) {
      const auto seen = p.observe(k, ego, {obstacle(1, 30.0, 2.0, 4.5, 1.8)});
      const double ex = seen[0].history.back().state.x - 30.0, ey = seen[0].history.back().state.y - 2.0;
      sx += ex;
      sxx += ex * ex;
      sy += ey;
      syy += ey * ey;
    }
    const double mx = sx / n, my = sy / n;
    const double stdx = std::sqrt(sxx / n - mx * mx), stdy = std::sqrt(syy / n - my * my);
    // Standard error of the sample σ is σ / sqrt(2n) ≈ 0.5 % of σ: 3 % is > 5 standard errors.
    EXPECT_NEAR(stdx, sigma, 0.03 * sigma) << "sigma " << sigma;
    EXPECT_NEAR(stdy, sigma, 0.03 * sigma) << "sigma " << sigma;
    EXPECT_NEAR(mx, 0.0, 5 * sigma / std::sqrt(n));
    EXPECT_NEAR(my, 0.0, 5 * sigma / std::sqrt(n));
  }
}

TEST(Perception, SegmentBlockedOnlyThroughTheInside) {
  core::OrientedBox b;
  b.center = core::Vec2(10, 0);
  b.length = 4;
  b.width = 2;
  EXPECT_TRUE(sim::segment_blocked_by_box({0, 0}, {20, 0}, b));
  EXPECT_FALSE(sim::segment_blocked_by_box({0, 2}, {20, 2}, b));
  EXPECT_FALSE(sim::segment_blocked_by_box({0, 0}, {7, 0}, b));   // ends before the box
  EXPECT_FALSE(sim::segment_blocked_by_box({0, 1}, {20, 1}, b));   // grazes the side
}

TEST(Perception, PresetsOfTheShippedFile) {
  const auto file = sim::default_config_path("perception.yaml");
  const auto names = sim::perception_preset_names(file);
  for (const char* n : {"ideal", "occlusion", "noise_0.01", "noise_0.1", "occlusion_noise_0.2"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  }
  const auto ideal = sim::perception_preset("ideal");
  EXPECT_FALSE(ideal.occlusion);
  EXPECT_EQ(ideal.noise_sigma_m, 0.0);
  const auto on = sim::perception_preset("occlusion_noise_0.2");
  EXPECT_TRUE(on.occlusion);
  EXPECT_DOUBLE_EQ(on.noise_sigma_m, 0.2);
  EXPECT_DOUBLE_EQ(sim::perception_preset("noise_0.1").noise_sigma_m, 0.1);
  EXPECT_THROW((void)sim::perception_preset("fog"), std::runtime_error);
}

}  // namespace
