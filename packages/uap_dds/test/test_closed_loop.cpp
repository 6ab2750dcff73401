// The DDS closed loop (three real processes over Fast DDS) against the in-process loop, and the
// faults: a killed prediction node (the planner goes on with aged predictions), a killed planner
// (the simulator brakes), missing peers and bad input (clear errors, bounded waits).
#include "uap_dds/launch.hpp"
#include "uap_dds/nodes.hpp"
#include "uap_experiments/evaluation.hpp"
#include "uap_sim/methods.hpp"
#include "uap_sim/perception.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>

namespace uap::dds {
namespace {

namespace fs = std::filesystem;

const fs::path kRepo = UAP_REPO_ROOT;
const fs::path kMethods = kRepo / "scenarios" / "experiments" / "methods.yaml";

LaunchRequest request(const fs::path& file, const std::string& method, int domain, const std::string& perception = "ideal") {
  LaunchRequest r;
  r.node_dir = UAP_DDS_NODE_DIR;
  r.options.scenario = file;
  r.options.method = method;
  r.options.perception = perception;
  r.options.methods_file = kMethods;
  r.options.domain_id = domain;
  r.options.timeouts.startup_s = 30.0;
  return r;
}

std::string describe(const LaunchResult& r) {
  std::string s = "domain " + std::to_string(r.domain_id) + ", error '" + r.error + "';";
  for (const auto& n : r.nodes) {
    s += " " + n.name + (n.exited ? " exit " + std::to_string(n.exit_code) : " signal " + std::to_string(n.signal)) +
         (n.stopped_by_launcher ? " (stopped)" : "");
  }
  return s;
}

struct Case {
  fs::path file;
  std::string method;
  std::string perception;
};

class Equivalence : public ::testing::TestWithParam<std::pair<Case, int>> {};

TEST_P(Equivalence, SameOutcomeAndEgoTrajectoryAsInProcess) {
  const auto& [c, domain] = GetParam();
  ASSERT_TRUE(fs::exists(c.file)) << c.file;
  const auto reg = sim::MethodRegistry::load(kMethods);
  sim::SimulationResult local;
  const experiments::ScenarioResult expected =
      experiments::evaluate_one(c.file, reg.spec(c.method), "", sim::perception_preset(c.perception), nullptr, &local);
  ASSERT_NE(expected.outcome, "error") << expected.error;
  ASSERT_NE(expected.outcome, "skipped") << expected.error;

  const LaunchResult r = launch(request(c.file, c.method, domain, c.perception));
  ASSERT_EQ(r.error, "") << describe(r);
  for (const auto& n : r.nodes) EXPECT_TRUE(n.exited && n.exit_code == 0) << describe(r);
  const auto& out = r.result.at("outcome");
  EXPECT_EQ(out.at("outcome").get<std::string>(), expected.outcome);
  EXPECT_EQ(out.at("outcome_step").get<int>(), expected.outcome_step);
  EXPECT_EQ(out.at("steps").get<int>(), expected.steps);
  EXPECT_EQ(out.at("planner").get<std::string>(), expected.planner);
  EXPECT_DOUBLE_EQ(out.at("mean_speed_mps").get<double>(), expected.mean_speed_mps);
  EXPECT_EQ(r.result.at("dds").at("aged_prediction_steps").get<int>(), 0);
  EXPECT_EQ(r.result.at("dds").at("trajectory_timeouts").get<int>(), 0);

  const auto& driven = r.result.at("driven");
  ASSERT_EQ(driven.size(), local.driven.states.size());
  for (std::size_t i = 0; i < driven.size(); ++i) {
    const auto& s = local.driven.states[i];
    const double want[7] = {s.t_s, s.x, s.y, s.yaw, s.v, s.a, s.curvature};
    for (int k = 0; k < 7; ++k) ASSERT_NEAR(driven[i][k].get<double>(), want[k], 1e-9) << "state " << i << " field " << k;
  }
  const auto& steps = r.result.at("steps");
  ASSERT_EQ(steps.size(), local.steps.size());
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const auto& st = local.steps[i];
    EXPECT_EQ(steps[i].at("status").get<std::string>(), std::string(core::to_string(st.status))) << "step " << st.step;
    EXPECT_EQ(steps[i].at("observed_ids").get<std::vector<int>>(), st.observed_ids) << "step " << st.step;
    if (st.risk_prediction >= 0) {
      EXPECT_NEAR(steps[i].at("risk_prediction").get<double>(), st.risk_prediction, 1e-9) << "step " << st.step;
    } else {
      EXPECT_TRUE(steps[i].at("risk_prediction").is_null());
    }
    if (st.risk_ground_truth >= 0) {
      EXPECT_NEAR(steps[i].at("risk_ground_truth").get<double>(), st.risk_ground_truth, 1e-9) << "step " << st.step;
    }
  }
}

const fs::path kGenerated = kRepo / "scenarios" / "default";
const fs::path kShared = UAP_SHARED_SCENARIOS;

INSTANTIATE_TEST_SUITE_P(
    FiveScenarios, Equivalence,
    ::testing::Values(std::pair{Case{kGenerated / "ZAM_UAPTJunction-1_1_T-1.xml", "cv", "ideal"}, 171},
                      std::pair{Case{kGenerated / "ZAM_UAPHighway-10_1_T-1.xml", "cv", "noise_0.1"}, 172},
                      std::pair{Case{kGenerated / "ZAM_UAPIntersection-1_1_T-1.xml", "oracle", "ideal"}, 173},
                      std::pair{Case{kShared / "DEU_Ffb-1_1_T-1.xml", "cv", "ideal"}, 174},
                      std::pair{Case{kShared / "ARG_Carcarana-4_5_T-1.xml", "cv", "occlusion"}, 175}),
    [](const auto& p) { return "domain" + std::to_string(p.param.second); });

TEST(Faults, KilledPredictionNodeLeavesThePlannerWithAgedPredictions) {
  LaunchRequest req = request(kGenerated / "ZAM_UAPTJunction-1_1_T-1.xml", "cv", 176);
  req.kill_prediction_at_cycle = 10;
  req.options.timeouts.prediction_deadline_s = 1.0;
  const auto t0 = std::chrono::steady_clock::now();
  const LaunchResult r = launch(req);
  ASSERT_EQ(r.error, "") << describe(r);
  ASSERT_EQ(r.nodes.size(), 3U);
  EXPECT_TRUE(r.nodes[0].exited && r.nodes[0].exit_code == 0) << describe(r);
  EXPECT_EQ(r.nodes[1].signal, SIGKILL) << describe(r);
  EXPECT_TRUE(r.nodes[2].exited && r.nodes[2].exit_code == 0) << describe(r);
  const int planned = r.result.at("outcome").at("steps").get<int>();
  const auto& dds = r.result.at("dds");
  // Every cycle from the kill on was planned with the prediction of cycle 9, aged.
  EXPECT_EQ(dds.at("aged_prediction_steps").get<int>(), planned - 10);
  EXPECT_NEAR(dds.at("max_prediction_age_s").get<double>(), 0.1 * (planned - 10), 1e-6);
  EXPECT_EQ(dds.at("trajectory_timeouts").get<int>(), 0);
  EXPECT_TRUE(domain_port_files(176).empty()) << "shared-memory leftovers of domain 176";
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 60.0);
}

TEST(Faults, KilledPlannerMeansEmergencyBrakingAndACleanExit) {
  LaunchRequest req = request(kGenerated / "ZAM_UAPTJunction-1_1_T-1.xml", "cv", 177);
  req.kill_planner_at_cycle = 5;
  req.options.timeouts.trajectory_deadline_s = 2.0;
  const auto t0 = std::chrono::steady_clock::now();
  const LaunchResult r = launch(req);
  ASSERT_EQ(r.error, "") << describe(r);
  EXPECT_TRUE(r.nodes[0].exited && r.nodes[0].exit_code == 0) << describe(r);
  EXPECT_TRUE(r.nodes[1].exited && r.nodes[1].exit_code == 0) << describe(r);
  EXPECT_EQ(r.nodes[2].signal, SIGKILL) << describe(r);
  const int planned = r.result.at("outcome").at("steps").get<int>();
  const auto& dds = r.result.at("dds");
  EXPECT_EQ(dds.at("trajectory_timeouts").get<int>(), planned - 5);
  EXPECT_EQ(dds.at("emergency_braking_steps").get<int>(), planned - 5);
  EXPECT_FALSE(dds.at("planner_gone_at_cycle").is_null()) << "the planner's departure was never noticed";
  const auto& steps = r.result.at("steps");
  for (int i = 5; i < planned; ++i) EXPECT_EQ(steps[i].at("status").get<std::string>(), "emergency") << "step " << i;
  // Braking at the maximum deceleration: the ego stops and stays stopped.
  const auto& last = r.result.at("driven").back();
  EXPECT_DOUBLE_EQ(last[4].get<double>(), 0.0);
  EXPECT_NE(r.result.at("outcome").at("outcome").get<std::string>(), "success");
  EXPECT_TRUE(domain_port_files(177).empty()) << "shared-memory leftovers of domain 177";
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 60.0);
}

TEST(Faults, SimulatorWithoutPeersGivesUpWithAMessage) {
  NodeOptions o;
  o.scenario = kGenerated / "ZAM_UAPTJunction-1_1_T-1.xml";
  o.method = "cv";
  o.methods_file = kMethods;
  o.domain_id = 178;
  o.timeouts.startup_s = 1.0;
  o.result_file = fs::temp_directory_path() / "uap_dds_test_no_peers.json";
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(run_sim_node(o), kNodeFailed);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  std::ifstream in(o.result_file);
  const nlohmann::json j = nlohmann::json::parse(in);
  const std::string e = j.at("error").get<std::string>();
  EXPECT_NE(e.find("did not connect on domain 178 within 1 s"), std::string::npos) << e;
  fs::remove(o.result_file);
}

TEST(Faults, UnknownMethodIsBadInputForEveryNode) {
  LaunchRequest req = request(kGenerated / "ZAM_UAPTJunction-1_1_T-1.xml", "no_such_method", 179);
  const auto t0 = std::chrono::steady_clock::now();
  const LaunchResult r = launch(req);
  for (const auto& n : r.nodes) EXPECT_TRUE(n.exited && n.exit_code == kNodeBadInput) << describe(r);
  EXPECT_NE(r.error.find("unknown method 'no_such_method'"), std::string::npos) << r.error;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 20.0);
}

TEST(Faults, BadInputOfTheSimulatorAloneDoesNotKeepTheOthersWaiting) {
  LaunchRequest req = request(kGenerated / "ZAM_UAPTJunction-1_1_T-1.xml", "cv", 170, "no_such_preset");
  const auto t0 = std::chrono::steady_clock::now();
  const LaunchResult r = launch(req);
  ASSERT_EQ(r.nodes.size(), 3U);
  EXPECT_EQ(r.sim_exit(), kNodeBadInput) << describe(r);
  EXPECT_NE(r.error.find("no_such_preset"), std::string::npos) << r.error;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 15.0) << describe(r);
}

// Leftovers of the killed nodes are cleaned by launch(); those of the in-process participant here.
class CleanSharedMemory : public ::testing::Environment {
 public:
  void TearDown() override { (void)clean_shared_memory(); }
};
const auto* const kClean = ::testing::AddGlobalTestEnvironment(new CleanSharedMemory);

}  // namespace
}  // namespace uap::dds
