// RefinerConfig: the shipped YAML holds the defaults; unknown keys and bad values are refused.
#include "uap_refiner/config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

namespace uap::refiner {
namespace {

TEST(RefinerConfig, ShippedFileHoldsTheDefaults) {
  const RefinerConfig c = load_refiner_config(UAP_REFINER_CONFIG);
  const RefinerConfig d;
  EXPECT_EQ(c.horizon_steps, d.horizon_steps);
  EXPECT_DOUBLE_EQ(c.dt_s, d.dt_s);
  EXPECT_DOUBLE_EQ(c.corridor_half_width_m, d.corridor_half_width_m);
  EXPECT_EQ(c.corridor_include_warm_start, d.corridor_include_warm_start);
  EXPECT_EQ(c.corridor_from_drivable_area, d.corridor_from_drivable_area);
  EXPECT_DOUBLE_EQ(c.corridor_probe_step_m, d.corridor_probe_step_m);
  EXPECT_DOUBLE_EQ(c.corridor_margin_m, d.corridor_margin_m);
  EXPECT_DOUBLE_EQ(c.max_lateral_acceleration_mps2, d.max_lateral_acceleration_mps2);
  EXPECT_DOUBLE_EQ(c.max_speed_mps, d.max_speed_mps);
  EXPECT_EQ(c.ipopt_options_file, d.ipopt_options_file);
  EXPECT_EQ(c.max_iter, d.max_iter);
  EXPECT_DOUBLE_EQ(c.max_cpu_time_s, d.max_cpu_time_s);
  EXPECT_DOUBLE_EQ(c.weights.speed, d.weights.speed);
  EXPECT_DOUBLE_EQ(c.weights.mean_speed, d.weights.mean_speed);
  EXPECT_DOUBLE_EQ(c.weights.heading, d.weights.heading);
  EXPECT_DOUBLE_EQ(c.weights.lateral, d.weights.lateral);
  EXPECT_DOUBLE_EQ(c.weights.jerk, d.weights.jerk);
  EXPECT_DOUBLE_EQ(c.weights.steering_rate, d.weights.steering_rate);
  EXPECT_DOUBLE_EQ(c.weights.steering_rate_abs, d.weights.steering_rate_abs);
  EXPECT_DOUBLE_EQ(c.weights.steering_rate_abs_eps, d.weights.steering_rate_abs_eps);
  EXPECT_DOUBLE_EQ(c.weights.acceleration, d.weights.acceleration);
  EXPECT_DOUBLE_EQ(c.weights.curvature, d.weights.curvature);
  EXPECT_DOUBLE_EQ(c.weights.risk, d.weights.risk);
  EXPECT_EQ(c.risk.enabled, d.risk.enabled);
  EXPECT_DOUBLE_EQ(c.risk.inflation_m, d.risk.inflation_m);
  EXPECT_DOUBLE_EQ(c.risk.harm_c, d.risk.harm_c);
  EXPECT_DOUBLE_EQ(c.risk.harm_k, d.risk.harm_k);
  EXPECT_DOUBLE_EQ(c.risk.harm_min, d.risk.harm_min);
  EXPECT_DOUBLE_EQ(c.risk.cutoff_m, d.risk.cutoff_m);
  EXPECT_DOUBLE_EQ(c.comparison.k_jerk, d.comparison.k_jerk);
  EXPECT_DOUBLE_EQ(c.comparison.k_steering_rate, d.comparison.k_steering_rate);
}

TEST(RefinerConfig, EveryTrialFileLoadsAndChangesSomeWeight) {
  // The weight trials (config/trials/) hold only the keys they change: each must still load, and
  // differ from the defaults somewhere in the weights or the comparison.
  const std::filesystem::path dir = std::filesystem::path(UAP_REFINER_CONFIG).parent_path() / "trials";
  const RefinerConfig d;
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    ++files;
    const RefinerConfig c = load_refiner_config(e.path().string());
    const RefinerWeights& w = c.weights;
    const bool differs = w.speed != d.weights.speed || w.mean_speed != d.weights.mean_speed ||
                         w.heading != d.weights.heading || w.lateral != d.weights.lateral || w.jerk != d.weights.jerk ||
                         w.steering_rate != d.weights.steering_rate || w.steering_rate_abs != d.weights.steering_rate_abs ||
                         w.steering_rate_abs_eps != d.weights.steering_rate_abs_eps ||
                         w.acceleration != d.weights.acceleration || w.curvature != d.weights.curvature ||
                         w.risk != d.weights.risk || c.comparison.k_jerk != d.comparison.k_jerk ||
                         c.comparison.k_steering_rate != d.comparison.k_steering_rate;
    EXPECT_TRUE(differs) << e.path() << " changes no weight";
    EXPECT_EQ(c.horizon_steps, d.horizon_steps) << e.path();
    EXPECT_EQ(c.max_iter, d.max_iter) << e.path();
  }
  EXPECT_GE(files, 10);
}

TEST(RefinerConfig, ReadsValuesAndRefusesBadOnes) {
  const RefinerConfig c = refiner_config_from_yaml(YAML::Load("{max_iter: 5, weights: {risk: 3.0}}"));
  EXPECT_EQ(c.max_iter, 5);
  EXPECT_DOUBLE_EQ(c.weights.risk, 3.0);
  EXPECT_THROW((void)refiner_config_from_yaml(YAML::Load("{nope: 1}")), std::invalid_argument);
  EXPECT_THROW((void)refiner_config_from_yaml(YAML::Load("{weights: {nope: 1}}")), std::invalid_argument);
  EXPECT_THROW((void)refiner_config_from_yaml(YAML::Load("{dt_s: -1}")), std::invalid_argument);
  const RefinerConfig a = refiner_config_from_yaml(YAML::Load("{weights: {steering_rate_abs: 4, steering_rate_abs_eps: 0.2}}"));
  EXPECT_DOUBLE_EQ(a.weights.steering_rate_abs, 4.0);
  EXPECT_DOUBLE_EQ(a.weights.steering_rate_abs_eps, 0.2);
  EXPECT_THROW((void)refiner_config_from_yaml(YAML::Load("{weights: {steering_rate_abs_eps: 0}}")), std::invalid_argument);
  EXPECT_THROW((void)refiner_config_from_yaml(YAML::Load("{weights: {steering_rate_abs: -1}}")), std::invalid_argument);
  EXPECT_THROW((void)refiner_config_from_yaml(YAML::Load("{horizon_steps: abc}")), std::invalid_argument);
  EXPECT_THROW((void)load_refiner_config("/nonexistent/refiner.yaml"), std::invalid_argument);
}

}  // namespace
}  // namespace uap::refiner
