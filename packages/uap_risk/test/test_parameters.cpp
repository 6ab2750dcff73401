// Tests of parameters.hpp: the shipped config/risk.yaml equals the defaults, overrides and errors.
#include "uap_risk/parameters.hpp"

#include <gtest/gtest.h>

#include <string>

namespace uap::risk {
namespace {

TEST(Parameters, ShippedConfigIsTheDefaults) {
  const RiskParameters p = load_risk_parameters(std::string(UAP_RISK_SOURCE_DIR) + "/config/risk.yaml");
  const RiskParameters d;
  EXPECT_EQ(p.model, d.model);
  EXPECT_EQ(p.cutoff_m, d.cutoff_m);
  EXPECT_EQ(p.tail_sigma, d.tail_sigma);
  EXPECT_EQ(p.sigma_floor_m, d.sigma_floor_m);
  EXPECT_EQ(p.zero_covariance_m2, d.zero_covariance_m2);
  EXPECT_EQ(p.ground_truth_covariance, d.ground_truth_covariance);
  EXPECT_EQ(p.harm.model, d.harm.model);
  EXPECT_EQ(p.harm.combination, d.harm.combination);
  EXPECT_EQ(p.harm.min_obstacle_mass_kg, d.harm.min_obstacle_mass_kg);
  EXPECT_EQ(p.cc_th1, d.cc_th1);
  EXPECT_EQ(p.cc_th2, d.cc_th2);
  EXPECT_EQ(p.eu_check, d.eu_check);
}

TEST(Parameters, Overrides) {
  const RiskParameters p = parse_risk_parameters(R"(
risk:
  model: maxR
  cutoff_m: 8
  ground_truth_covariance_m2: [[0.2, 0.05], [0.05, 0.3]]
  harm: {model: ignore_angle, combination: max}
  collision_check: {cc_th1: 0.1, cc_th2: 0.2, eu_variant: ic}
)");
  EXPECT_EQ(p.model, "maxR");
  EXPECT_EQ(p.cutoff_m, 8.0);
  EXPECT_EQ(p.ground_truth_covariance(0, 1), 0.05);
  EXPECT_EQ(p.harm.model, HarmModel::ignore_angle);
  EXPECT_EQ(p.harm.combination, HarmCombination::max);
  EXPECT_EQ(p.cc_th1, 0.1);
  EXPECT_EQ(p.eu_check, CheckVariant::ic);
}

void expect_error(const std::string& yaml, const std::string& fragment) {
  try {
    (void)parse_risk_parameters(yaml, "test.yaml");
    FAIL() << "no error for " << yaml;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("test.yaml"), std::string::npos) << e.what();
  }
}

TEST(Parameters, ClearErrors) {
  expect_error("risk: {cutoff: 5}", "cutoff: unknown key");
  expect_error("risk: {cutoff_m: -1}", "cutoff_m");
  expect_error("risk: {cutoff_m: abc}", "cutoff_m: not a number");
  expect_error("risk: {harm: {model: fancy}}", "harm.model");
  expect_error("risk: {collision_check: {cc_th1: 1.5}}", "cc_th1");
  expect_error("risk: {ground_truth_covariance_m2: [[1, 2], [2, 1]]}", "ground_truth_covariance_m2");
  expect_error("risk: [1, 2", "not valid YAML");
  EXPECT_THROW((void)load_risk_parameters("/nonexistent/risk.yaml"), std::invalid_argument);
}

}  // namespace
}  // namespace uap::risk
