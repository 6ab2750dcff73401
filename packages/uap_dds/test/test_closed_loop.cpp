// The DDS closed loop (three real processes over Fast DDS) against the in-process loop, and the
// faults: a killed prediction node (the planner goes on with aged predictions), a killed planner
// (the simulator brakes), a killed simulator (no hang, no leftovers), missing peers and bad input
// (clear errors, bounded waits).
#include "clean_shared_memory.hpp"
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

LaunchRequest request(const fs::path& file, const std::string& method, int domain, const std::string& perception = "ideal",
                      const std::string& planner = "") {
  LaunchRequest r;
  r.node_dir = UAP_DDS_NODE_DIR;
  r.options.scenario = file;
  r.options.method = method;
  r.options.perception = perception;
  r.options.planner = planner;
  r.options.methods_file = kMethods;
  r.options.domain_id = domain;
  r.options.timeouts.startup_s = 30.0;
  return r;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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
  std::string planner;  ///< "" = the method's
};

class Equivalence : public ::testing::TestWithParam<std::pair<Case, int>> {};

TEST_P(Equivalence, SameOutcomeAndEgoTrajectoryAsInProcess) {
  const auto& [c, domain] = GetParam();
  ASSERT_TRUE(fs::exists(c.file)) << c.file;
  const auto reg = sim::MethodRegistry::load(kMethods);
  sim::SimulationResult local;
  const experiments::ScenarioResult expected =
      experiments::evaluate_one(c.file, reg.spec(c.method), c.planner, sim::perception_preset(c.perception), nullptr, &local);
  ASSERT_NE(expected.outcome, "error") << expected.error;
  ASSERT_NE(expected.outcome, "skipped") << expected.error;

  const LaunchResult r = launch(request(c.file, c.method, domain, c.perception, c.planner));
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
    SevenRuns, Equivalence,
    ::testing::Values(std::pair{Case{kGenerated / "ZAM_UAPTJunction-1_1_T-1.xml", "cv", "ideal", ""}, 171},
                      std::pair{Case{kGenerated / "ZAM_UAPHighway-10_1_T-1.xml", "cv", "noise_0.1", ""}, 172},
                      std::pair{Case{kGenerated / "ZAM_UAPIntersection-1_1_T-1.xml", "oracle", "ideal", ""}, 173},
                      std::pair{Case{kShared / "DEU_Ffb-1_1_T-1.xml", "cv", "ideal", ""}, 174},
                      std::pair{Case{kShared / "ARG_Carcarana-4_5_T-1.xml", "cv", "occlusion", ""}, 175},
                      // the comprehensive ensemble (network members in the prediction node) and the
                      // refined planner (Ipopt in the planner node)
                      std::pair{Case{kGenerated / "ZAM_UAPTJunction-1_1_T-1.xml", "sau_lau_eu_avgr", "ideal", ""}, 178},
                      std::pair{Case{kGenerated / "ZAM_UAPHighway-10_1_T-1.xml", "cv", "ideal", "refined"}, 179}),
    [](const auto& p) { return "domain" + std::to_string(p.param.second); });

/// The fault runs: the T-junction with "cv", one node killed by fault injection.
class Faults : public ::testing::Test {
 protected:
  /// Launches the run on `domain` with `killed` SIGKILLed at `cycle` and the deadline of the node
  /// waiting on it set to `deadline_s`, and checks what every such run gives: a result, the other
  /// two nodes exiting 0, no shared-memory leftovers of the domain, all within 60 s.
  void launch_killing(NodeRole killed, int cycle, int domain, double deadline_s) {
    LaunchRequest req = request(kGenerated / "ZAM_UAPTJunction-1_1_T-1.xml", "cv", domain);
    if (killed == NodeRole::prediction) {
      req.kill_prediction_at_cycle = cycle;
      req.options.timeouts.prediction_deadline_s = deadline_s;
    } else {
      req.kill_planner_at_cycle = cycle;
      req.options.timeouts.trajectory_deadline_s = deadline_s;
    }
    const auto t0 = std::chrono::steady_clock::now();
    run_ = launch(req);
    ASSERT_EQ(run_.error, "") << describe(run_);
    ASSERT_EQ(run_.nodes.size(), 3U);
    for (const NodeRole role : {NodeRole::sim, NodeRole::prediction, NodeRole::planner}) {
      const NodeRun& n = run_.nodes[static_cast<std::size_t>(role)];
      if (role == killed) {
        EXPECT_EQ(n.signal, SIGKILL) << describe(run_);
      } else {
        EXPECT_TRUE(n.exited && n.exit_code == 0) << describe(run_);
      }
    }
    EXPECT_TRUE(domain_port_files(domain).empty()) << "shared-memory leftovers of domain " << domain;
    EXPECT_LT(seconds_since(t0), 60.0);
    planned_ = run_.result.at("outcome").at("steps").get<int>();
  }

  LaunchResult run_;
  int planned_ = 0;  ///< the steps of the run
};

TEST_F(Faults, KilledPredictionNodeLeavesThePlannerWithAgedPredictions) {
  ASSERT_NO_FATAL_FAILURE(launch_killing(NodeRole::prediction, 10, 176, 1.0));
  const auto& dds = run_.result.at("dds");
  // Every cycle from the kill on was planned with the prediction of cycle 9, aged.
  EXPECT_EQ(dds.at("aged_prediction_steps").get<int>(), planned_ - 10);
  EXPECT_NEAR(dds.at("max_prediction_age_s").get<double>(), 0.1 * (planned_ - 10), 1e-6);
  EXPECT_EQ(dds.at("trajectory_timeouts").get<int>(), 0);
}

TEST_F(Faults, KilledPlannerMeansEmergencyBrakingAndACleanExit) {
  ASSERT_NO_FATAL_FAILURE(launch_killing(NodeRole::planner, 5, 177, 2.0));
  const auto& dds = run_.result.at("dds");
  EXPECT_EQ(dds.at("trajectory_timeouts").get<int>(), planned_ - 5);
  EXPECT_EQ(dds.at("emergency_braking_steps").get<int>(), planned_ - 5);
  EXPECT_FALSE(dds.at("planner_gone_at_cycle").is_null()) << "the planner's departure was never noticed";
  const auto& steps = run_.result.at("steps");
  for (int i = 5; i < planned_; ++i) EXPECT_EQ(steps[i].at("status").get<std::string>(), "emergency") << "step " << i;
  // Braking at the maximum deceleration: the ego stops and stays stopped.
  const auto& last = run_.result.at("driven").back();
  EXPECT_DOUBLE_EQ(last[4].get<double>(), 0.0);
  EXPECT_NE(run_.result.at("outcome").at("outcome").get<std::string>(), "success");
}

TEST_F(Faults, KilledSimulatorEndsTheRunWithoutAHangOrLeftovers) {
  LaunchRequest req = request(kGenerated / "ZAM_UAPTJunction-1_1_T-1.xml", "cv", 180);
  req.kill_sim_at_cycle = 8;
  const auto t0 = std::chrono::steady_clock::now();
  const LaunchResult r = launch(req);
  ASSERT_EQ(r.nodes.size(), 3U);
  EXPECT_EQ(r.nodes[static_cast<std::size_t>(NodeRole::sim)].signal, SIGKILL) << describe(r);
  // The fault is recorded (no result from a simulator that died), the other two nodes are gone
  // within the launcher's grace (on their own or stopped), and the domain is clean.
  EXPECT_NE(r.error.find("wrote no result"), std::string::npos) << describe(r);
  for (const NodeRole role : {NodeRole::prediction, NodeRole::planner}) {
    const NodeRun& n = r.nodes[static_cast<std::size_t>(role)];
    EXPECT_TRUE(n.exited || n.stopped_by_launcher) << describe(r);
  }
  EXPECT_TRUE(domain_port_files(180).empty()) << "shared-memory leftovers of domain 180";
  EXPECT_LT(seconds_since(t0), 40.0);
}

TEST_F(Faults, SimulatorWithoutPeersGivesUpWithAMessage) {
  NodeOptions o;
  o.scenario = kGenerated / "ZAM_UAPTJunction-1_1_T-1.xml";
  o.method = "cv";
  o.methods_file = kMethods;
  o.domain_id = 178;
  o.timeouts.startup_s = 1.0;
  o.result_file = fs::temp_directory_path() / "uap_dds_test_no_peers.json";
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(run_sim_node(o), kNodeFailed);
  EXPECT_LT(seconds_since(t0), 5.0);
  std::ifstream in(o.result_file);
  const nlohmann::json j = nlohmann::json::parse(in);
  const std::string e = j.at("error").get<std::string>();
  EXPECT_NE(e.find("did not connect on domain 178 within 1 s"), std::string::npos) << e;
  fs::remove(o.result_file);
}

TEST_F(Faults, UnknownMethodIsBadInputForEveryNode) {
  LaunchRequest req = request(kGenerated / "ZAM_UAPTJunction-1_1_T-1.xml", "no_such_method", 179);
  const auto t0 = std::chrono::steady_clock::now();
  const LaunchResult r = launch(req);
  for (const auto& n : r.nodes) EXPECT_TRUE(n.exited && n.exit_code == kNodeBadInput) << describe(r);
  EXPECT_NE(r.error.find("unknown method 'no_such_method'"), std::string::npos) << r.error;
  EXPECT_LT(seconds_since(t0), 20.0);
}

TEST_F(Faults, BadInputOfTheSimulatorAloneDoesNotKeepTheOthersWaiting) {
  LaunchRequest req = request(kGenerated / "ZAM_UAPTJunction-1_1_T-1.xml", "cv", 170, "no_such_preset");
  const auto t0 = std::chrono::steady_clock::now();
  const LaunchResult r = launch(req);
  ASSERT_EQ(r.nodes.size(), 3U);
  EXPECT_EQ(r.sim_exit(), kNodeBadInput) << describe(r);
  EXPECT_NE(r.error.find("no_such_preset"), std::string::npos) << r.error;
  EXPECT_LT(seconds_since(t0), 15.0) << describe(r);
}

}  // namespace
}  // namespace uap::dds
