// The launcher of the DDS closed loop (`uap dds-run`, the tests): starts uap_sim_node,
// uap_prediction_node and uap_planner_node on one domain, waits for them (each with a bound), and
// returns the simulator's result; cleans shared-memory leftovers afterwards.
#pragma once

#include "uap_dds/nodes.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace uap::dds {

struct LaunchRequest {
  NodeOptions options;                ///< scenario, method, planner, perception, methods, domain, timeouts
  std::filesystem::path node_dir;     ///< where the node executables are; "" = find_node_dir()
  std::filesystem::path timeouts_file;  ///< handed to every node as --config ("" = none)
  int kill_prediction_at_cycle = -1;  ///< fault injection (tests): SIGKILL the prediction node at that cycle
  int kill_planner_at_cycle = -1;     ///< fault injection (tests): SIGKILL the planner node at that cycle
  int kill_sim_at_cycle = -1;         ///< fault injection (tests): SIGKILL the simulator node before that cycle
  bool verbose = false;               ///< nodes log every cycle
  bool clean_shm = true;              ///< run `fastdds shm clean` after the run
};

struct NodeRun {
  std::string name;
  int pid = -1;
  bool exited = false;     ///< exited normally (exit_code valid)
  int exit_code = -1;
  int signal = 0;          ///< the signal that ended it, 0 if none
  bool stopped_by_launcher = false;  ///< did not exit in time after the simulator ended
  double wall_s = 0.0;
};

struct LaunchResult {
  int domain_id = 0;
  std::vector<NodeRun> nodes;  ///< sim, prediction, planner
  nlohmann::json result;       ///< what uap_sim_node wrote (null when it wrote nothing)
  std::string error;           ///< why there is no result, "" when there is one
  bool shm_cleaned = false;
  int shm_ports_removed = 0;   ///< port files of this domain a killed node left behind (removed)
  /// The simulator's exit status (NodeExit), -1 when it did not exit normally.
  [[nodiscard]] int sim_exit() const { return nodes.empty() || !nodes[0].exited ? -1 : nodes[0].exit_code; }
};

/// $UAP_DDS_NODE_DIR, the folder of the running executable, the install prefix's bin, the build
/// folder: the first holding uap_sim_node. Throws std::runtime_error listing where it looked.
[[nodiscard]] std::filesystem::path find_node_dir();

/// Runs the three nodes to the end. Throws std::runtime_error when a node cannot be started.
[[nodiscard]] LaunchResult launch(const LaunchRequest& request);

/// `fastdds shm clean` (removes shared-memory files no live process holds); false when the tool
/// is missing or failed.
bool clean_shared_memory();

/// The /dev/shm port files (`fastrtps_port<N>`, `sem.fastrtps_port<N>_mutex`) of a domain's port
/// range [7400 + 250 d, 7400 + 250 d + 249]. A process killed while it had a port open keeps the
/// port's reference count up, so even the ports of peers that exited normally stay; `fastdds shm
/// clean` does not see them. Call only when no process of the domain runs any more.
[[nodiscard]] std::vector<std::filesystem::path> domain_port_files(int domain_id);
int remove_domain_port_files(int domain_id);

}  // namespace uap::dds
