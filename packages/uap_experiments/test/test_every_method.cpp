// Every method of scenarios/experiments/methods.yaml runs one scenario end to end (issue 9): the
// model loads, the predictor, risk model and planner compose, and the run reaches an outcome.
#include "uap_experiments/evaluation.hpp"
#include "uap_sim/methods.hpp"
#include "uap_sim/perception.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;
namespace sim = uap::sim;
namespace experiments = uap::experiments;

namespace {

fs::path methods_file() { return fs::path(UAP_REPO_ROOT) / "scenarios/experiments/methods.yaml"; }

std::vector<std::string> method_names() { return sim::MethodRegistry::load(methods_file()).names(); }

class EveryMethod : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryMethod, RunsOneScenarioEndToEnd) {
  const auto reg = sim::MethodRegistry::load(methods_file());
  // a short generated highway (64 planned steps) from the shipped default suite
  const fs::path file = fs::path(UAP_REPO_ROOT) / "scenarios/default/ZAM_UAPHighway-15_1_T-1.xml";
  const experiments::ScenarioResult r = experiments::evaluate_one(file, reg.spec(GetParam()), "", sim::perception_preset("ideal"));
  EXPECT_NE(r.outcome, "error") << r.error;
  EXPECT_NE(r.outcome, "skipped") << r.error;
  EXPECT_GT(r.steps, 0);
  EXPECT_EQ(r.method, GetParam());
}

TEST(TrajectronMethods, EachSucceedsOnADefaultScenario) {
  // The CVAE baseline's three rows (Table 2 rows 4-6) plan with its 4-mode PredictionSet under
  // wR / mlR / maxR and reach the goal of a default highway (issue 24).
  const auto reg = sim::MethodRegistry::load(methods_file());
  const fs::path file = fs::path(UAP_REPO_ROOT) / "scenarios/default/ZAM_UAPHighway-15_1_T-1.xml";
  for (const char* m : {"trajectron_wr", "trajectron_mlr", "trajectron_maxr"}) {
    const experiments::ScenarioResult r = experiments::evaluate_one(file, reg.spec(m), "", sim::perception_preset("ideal"));
    EXPECT_EQ(r.outcome, "success") << m << ": " << r.error << " " << r.failure_cause;
  }
}

INSTANTIATE_TEST_SUITE_P(MethodsYaml, EveryMethod, ::testing::ValuesIn(method_names()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
