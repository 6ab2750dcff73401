// Tests of risk_case.hpp: the shipped example evaluates with every model, and bad input is named
// by its JSON path (non-positive-definite Sigma, weights not summing to 1, NaN, missing keys).
#include "uap_risk/risk_case.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <string>

namespace uap::risk {
namespace {

using nlohmann::json;

json example() {
  std::ifstream in(std::string(UAP_RISK_SOURCE_DIR) + "/examples/oncoming_and_pedestrian.json");
  return json::parse(in);
}

TEST(RiskCase, ExamplePrintsEveryModel) {
  const json out = evaluate_case(example());
  for (const auto& name : risk_model_names()) EXPECT_TRUE(out["models"].contains(name)) << name;
  const json& totals = out["totals"];
  for (const char* key : {"sau", "wR", "mlR", "maxR", "calib", "calib_sau", "eu_only", "avgR", "eu_maxR",
                          "deterministic", "ground_truth"}) {
    ASSERT_TRUE(totals.contains(key)) << key;
    ASSERT_TRUE(totals[key].is_number()) << key;
    EXPECT_GE(totals[key].get<double>(), 0.0);
  }
  for (const char* key : {"wR_avgR", "wR_maxR", "mlR_avgR", "mlR_maxR", "maxR_avgR", "maxR_maxR"}) {
    ASSERT_TRUE(totals["comprehensive"].contains(key)) << key;
  }
  EXPECT_GT(totals["sau"].get<double>(), 0.0);  // the example collides with the car
  EXPECT_GE(totals["maxR"].get<double>(), totals["wR"].get<double>());
  EXPECT_GE(totals["comprehensive"]["maxR_maxR"].get<double>(), totals["comprehensive"]["wR_avgR"].get<double>());
  // Raw breakdown: 2 members x 2 modes x 30 steps for the car, 1 x 1 x 30 for the pedestrian.
  ASSERT_EQ(out["obstacles"].size(), 2u);
  const json& car = out["obstacles"][0];
  EXPECT_EQ(car["id"], 12);
  ASSERT_EQ(car["members"].size(), 2u);
  ASSERT_EQ(car["members"][0]["modes"].size(), 2u);
  EXPECT_EQ(car["members"][0]["modes"][0]["p_collision"].size(), 30u);
  EXPECT_EQ(car["members"][0]["modes"][0]["harm"].size(), 30u);
  for (const char* v : {"sau", "lau", "ic", "mc", "layered"}) {
    ASSERT_TRUE(out["checks"].contains(v)) << v;
    EXPECT_TRUE(out["checks"][v]["pass"].is_boolean());
  }
  EXPECT_FALSE(out["checks"]["sau"]["pass"].get<bool>());  // the ego drives into the car's mean
}

void expect_error(json c, const std::string& message) {
  try {
    (void)evaluate_case(c);
    FAIL() << "no error, expected " << message;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
  }
}

TEST(RiskCase, NonPositiveDefiniteCovariance) {
  json c = example();
  c["obstacles"][0]["prediction"]["members"][1]["modes"][0]["steps"][4]["cov"] = {{1.0, 2.0}, {2.0, 1.0}};
  expect_error(c, "obstacles[0].prediction.members[1].modes[0].steps[4].cov: not positive definite");
  c = example();
  c["obstacles"][1]["prediction"]["members"][0]["modes"][0]["steps"][2]["cov"] = {{0.0, 0.0}, {0.0, 0.0}};
  expect_error(c, "obstacles[1].prediction.members[0].modes[0].steps[2].cov: not positive definite");
  c = example();
  c["obstacles"][0]["prediction"]["members"][0]["modes"][1]["steps"][0]["cov"] = {{1.0, 0.2}, {0.1, 1.0}};
  expect_error(c, "obstacles[0].prediction.members[0].modes[1].steps[0].cov: not symmetric");
}

TEST(RiskCase, WeightsNotSummingToOne) {
  json c = example();
  c["obstacles"][0]["prediction"]["members"][1]["modes"][1]["weight"] = 0.2;
  expect_error(c, "obstacles[0].prediction.members[1]: mode weights sum to 0.9, not 1");
  c = example();
  c["obstacles"][0]["prediction"]["members"][0]["modes"][0]["weight"] = -0.1;
  expect_error(c, "obstacles[0].prediction.members[0].modes[0].weight: must be in [0, 1]");
}

TEST(RiskCase, NotANumber) {
  json c = example();
  c["obstacles"][0]["prediction"]["members"][0]["modes"][0]["steps"][7]["mean"][1] =
      std::numeric_limits<double>::quiet_NaN();
  expect_error(c, "obstacles[0].prediction.members[0].modes[0].steps[7].mean[1]: not a finite number");
  c = example();
  c["ego"]["states"][3]["x"] = "fast";
  expect_error(c, "ego.states[3].x: must be a number");
}

TEST(RiskCase, StructuralErrors) {
  json c = example();
  c.erase("ego");
  expect_error(c, "ego: missing");
  c = example();
  c["obstacles"][0]["prediction"]["members"][1]["modes"].erase(1);
  expect_error(c, "obstacles[0].prediction.members[1].modes: every member needs the same number of modes");
  c = example();
  c["obstacles"][1]["type"] = "spaceship";
  expect_error(c, "obstacles[1].type: 'spaceship' is not a CommonRoad obstacle type");
  c = example();
  c["obstacles"][1]["id"] = 12;
  expect_error(c, "obstacles[1].id: duplicate obstacle id 12");
  c = example();
  c["parameters"]["cutoff_m"] = -2;
  expect_error(c, "cutoff_m");
}

TEST(RiskCase, GroundTruthNeedsStatesForEveryObstacle) {
  json c = example();
  c["obstacles"][1].erase("states");
  const json out = evaluate_case(c);
  EXPECT_TRUE(out["totals"]["ground_truth"].is_null());
}

}  // namespace
}  // namespace uap::risk
