// The three processes of the DDS closed loop (DESIGN §9) as functions, so each executable is a
// thin main and tests can see the options. One cycle: the simulator publishes the observation
// (ego state + perceived obstacles), the prediction node answers with the PredictionSet, the
// planner node with the trajectory; the simulator executes its first step.
#pragma once

#include <filesystem>
#include <string>

namespace uap::dds {

/// The deadlines and timeouts of the nodes [s] (config/dds.yaml documents each).
struct NodeTimeouts {
  double startup_s = 20.0;               ///< every node: its peers must match within this
  double prediction_deadline_s = 5.0;    ///< planner: this cycle's prediction, else plan with the last (aged)
  double trajectory_deadline_s = 20.0;   ///< simulator: this cycle's trajectory, else emergency braking
  double idle_s = 60.0;                  ///< prediction / planner: the next observation (the simulator died?)
};

/// Reads the `timeouts:` map of a YAML file (keys as in NodeTimeouts, seconds). Throws
/// std::runtime_error naming the file and the key.
[[nodiscard]] NodeTimeouts load_timeouts(const std::filesystem::path& file);

enum class NodeRole { sim = 0, prediction = 1, planner = 2 };
/// "uap_sim_node", "uap_prediction_node", "uap_planner_node".
[[nodiscard]] const char* node_name(NodeRole role);

struct NodeOptions {
  std::filesystem::path scenario;      ///< CommonRoad file (every node reads it: fixtures, oracle)
  std::string method;                  ///< method name of the methods file
  std::string planner;                 ///< planner override (sampling | refined), "" = the method's
  std::string perception = "ideal";    ///< perception preset (simulator)
  std::filesystem::path methods_file;  ///< "" = uap_sim's MethodRegistry::default_file()
  int domain_id = -1;                  ///< < 0: from the environment (UAP_DDS_DOMAIN, ROS_DOMAIN_ID)
  NodeTimeouts timeouts;
  std::filesystem::path result_file;   ///< simulator: where the run's JSON goes ("" = stdout)
  /// Fault injection for tests: the node SIGKILLs itself on the observation of this cycle (-1 = never).
  int fault_kill_at_cycle = -1;
  bool verbose = false;
};

/// Exit status of a node: 0 done, 1 the loop broke (a peer never came or went away where that
/// cannot be recovered), 2 bad input or usage.
enum NodeExit : int { kNodeOk = 0, kNodeFailed = 1, kNodeBadInput = 2 };

[[nodiscard]] int run_sim_node(const NodeOptions& options);
[[nodiscard]] int run_prediction_node(const NodeOptions& options);
[[nodiscard]] int run_planner_node(const NodeOptions& options);

/// The command line of a node (`--help` on each); parses, installs SIGINT/SIGTERM handlers, runs.
[[nodiscard]] int node_main(NodeRole role, int argc, char** argv);

}  // namespace uap::dds
