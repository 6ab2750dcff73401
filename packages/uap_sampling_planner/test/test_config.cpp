// Config loading: the shipped file equals the defaults, overrides, and clear errors.
#include "uap_sampling_planner/config.hpp"
#include "uap_sampling_planner/sampling_planner.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace uap::planning {

namespace {
std::string error_of(const std::string& yaml) {
  try {
    (void)parse_sampling_planner_config(yaml, "test.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Config, ShippedFileEqualsBuiltInDefaults) {
  const SamplingPlannerConfig file = load_sampling_planner_config(UAP_PLANNER_CONFIG);
  EXPECT_EQ(YAML::Dump(to_yaml(file)), YAML::Dump(to_yaml(SamplingPlannerConfig{})));
  EXPECT_EQ(file.primary_count(), 225);
  EXPECT_EQ(file.emergency_count(), 16);
  EXPECT_EQ(file.horizon_steps(), 30);
}

TEST(Config, KeysOverrideDefaults) {
  const auto c = parse_sampling_planner_config(
      "sampling: {horizon_s: 2.0, lateral_offsets: 5}\ncost: {k_risk: 7}\nselection: {min_passing_tier: valid}\n");
  EXPECT_DOUBLE_EQ(c.sampling.horizon_s, 2.0);
  EXPECT_EQ(c.horizon_steps(), 20);
  EXPECT_EQ(c.sampling.lateral_offsets, 5);
  EXPECT_DOUBLE_EQ(c.cost.k_risk, 7.0);
  EXPECT_EQ(c.selection.min_passing_tier, core::CandidateTier::valid);
  EXPECT_DOUBLE_EQ(c.cost.k_target, SamplingPlannerConfig{}.cost.k_target);
}

TEST(Config, RoundTripsThroughYaml) {
  SamplingPlannerConfig c;
  c.sampling.velocity_samples = 9;
  c.checks.road_boundary = false;
  const auto back = sampling_planner_config_from_yaml(to_yaml(c));
  EXPECT_EQ(YAML::Dump(to_yaml(back)), YAML::Dump(to_yaml(c)));
}

TEST(Config, OverridesByDottedKey) {
  const auto c = with_overrides(SamplingPlannerConfig{}, {{"sampling.horizon_s", "2.0"}, {"emergency.enabled", "false"}});
  EXPECT_EQ(c.horizon_steps(), 20);
  EXPECT_EQ(c.emergency_count(), 0);
  EXPECT_THROW((void)with_overrides(SamplingPlannerConfig{}, {{"sampling.nope", "1"}}), std::invalid_argument);
  EXPECT_THROW((void)with_overrides(SamplingPlannerConfig{}, {{"horizon_s", "1"}}), std::invalid_argument);
}

TEST(Config, ErrorsNameTheSourceAndTheKey) {
  EXPECT_NE(error_of("sampling: {horizon: 3}").find("test.yaml: unknown key 'sampling.horizon'"), std::string::npos);
  EXPECT_NE(error_of("samplin: {}").find("unknown section 'samplin'"), std::string::npos);
  EXPECT_NE(error_of("sampling: {lateral_offsets: many}").find("sampling.lateral_offsets: cannot read 'many' as an integer"),
            std::string::npos);
  EXPECT_NE(error_of("sampling: {dt_s: -0.1}").find("sampling.dt_s"), std::string::npos);
  EXPECT_NE(error_of("sampling: {horizon_s: 3.05}").find("whole number"), std::string::npos);
  EXPECT_NE(error_of("selection: {min_passing_tier: infeasible}").find("min_passing_tier"), std::string::npos);
  EXPECT_NE(error_of("cost: {k_risk: -1}").find("cost.k_risk"), std::string::npos);
  EXPECT_NE(error_of("sampling: [1, 2]").find("must be a map"), std::string::npos);
  EXPECT_NE(error_of("sampling: {horizon_s: [1]}").find("expected a scalar"), std::string::npos);
  EXPECT_NE(error_of("{{{").find("YAML syntax error"), std::string::npos);
  EXPECT_THROW((void)load_sampling_planner_config("/nonexistent/planner.yaml"), std::invalid_argument);
}

TEST(Config, PlannerFromNodeAndFile) {
  const auto p = make_sampling_planner(YAML::Load("sampling_planner: {sampling: {velocity_samples: 4}}"));
  EXPECT_EQ(p->config().primary_count(), 75);
  EXPECT_EQ(p->name(), "sampling");
  EXPECT_EQ(make_sampling_planner_from_file(UAP_PLANNER_CONFIG)->config().primary_count(), 225);
}

TEST(SamplingPlannerConfig, APresetBesideTheSectionIsRefusedNotIgnored) {
  // `preset:` one level above `sampling_planner:` was read as nothing: the paper preset ran.
  try {
    (void)sampling_planner_config_from_yaml(
        YAML::Load("preset: goal_directed\nsampling_planner:\n  selection:\n    fallback_by_risk: true\n"), "trial.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("trial.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'preset'"), std::string::npos) << e.what();
  }
  const auto c = sampling_planner_config_from_yaml(YAML::Load("sampling_planner:\n  preset: goal_directed\n"), "ok.yaml");
  EXPECT_EQ(c.sampling.position_targets, sampling_planner_preset("goal_directed").sampling.position_targets);
}

}  // namespace uap::planning
