// The nodes' command line (CLI11) and the timeouts file.
#include "uap_dds/nodes.hpp"

#include "uap_core/yaml_file.hpp"
#include "uap_dds/session.hpp"

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include <iostream>

namespace uap::dds {

const char* node_name(NodeRole role) {
  switch (role) {
    case NodeRole::sim: return "uap_sim_node";
    case NodeRole::prediction: return "uap_prediction_node";
    case NodeRole::planner: return "uap_planner_node";
  }
  return "uap_node";
}

NodeTimeouts load_timeouts(const std::filesystem::path& file) {
  const YAML::Node root = core::load_yaml_file(file, "");
  NodeTimeouts t;
  const YAML::Node n = root["timeouts"];
  if (!n) return t;
  if (!n.IsMap()) throw std::runtime_error(file.string() + ": 'timeouts' is not a map");
  for (const auto& kv : n) {
    const std::string key = kv.first.as<std::string>();
    double* field = key == "startup_s"               ? &t.startup_s
                    : key == "prediction_deadline_s" ? &t.prediction_deadline_s
                    : key == "trajectory_deadline_s" ? &t.trajectory_deadline_s
                    : key == "idle_s"                ? &t.idle_s
                                                     : nullptr;
    if (field == nullptr) {
      throw std::runtime_error(file.string() + ": timeouts: unknown key '" + key +
                               "' (known: startup_s, prediction_deadline_s, trajectory_deadline_s, idle_s)");
    }
    try {
      *field = kv.second.as<double>();
    } catch (const YAML::Exception&) {
      throw std::runtime_error(file.string() + ": timeouts." + key + ": not a number");
    }
    if (!(*field > 0.0)) throw std::runtime_error(file.string() + ": timeouts." + key + ": must be > 0 s");
  }
  return t;
}

int node_main(NodeRole role, int argc, char** argv) {
  const std::string name = node_name(role);
  const char* what = role == NodeRole::sim          ? "runs the scenario, publishes each cycle's observation, applies the trajectory it receives"
                     : role == NodeRole::prediction ? "runs the method's predictor on each observation and publishes the PredictionSet"
                                                    : "runs the method's planner and risk model and publishes the trajectory";
  CLI::App app{name + ": the DDS closed loop's " + (role == NodeRole::sim ? "simulator" : role == NodeRole::prediction ? "predictor" : "planner") +
               " process; " + what + ". Domain id: --domain, else $UAP_DDS_DOMAIN, else $ROS_DOMAIN_ID, else 0. "
               "Normally started by `uap dds-run`."};
  NodeOptions o;
  std::string scenario, methods, config, result, domain;
  double startup = -1, pred = -1, traj = -1, idle = -1;
  app.add_option("FILE", scenario, "CommonRoad scenario")->required();
  app.add_option("--method", o.method, "method name from the methods file")->required();
  app.add_option("--planner", o.planner, "planner type (sampling|refined), for methods that take one");
  app.add_option("--perception", o.perception, "perception preset (simulator; default ideal)");
  app.add_option("--methods", methods, "methods file (default scenarios/experiments/methods.yaml)");
  app.add_option("--domain", domain, "DDS domain id [0, 232]");
  app.add_option("--config", config, "timeouts YAML (packages/uap_dds/config/dds.yaml)");
  app.add_option("--startup-timeout", startup, "seconds for the peers to match");
  if (role == NodeRole::planner) app.add_option("--prediction-deadline", pred, "seconds to wait for a cycle's prediction");
  if (role == NodeRole::sim) {
    app.add_option("--trajectory-deadline", traj, "seconds to wait for a cycle's trajectory");
    app.add_option("--result", result, "write the run (JSON) to this file instead of stdout");
    app.add_option("--fault-kill-at-cycle", o.fault_kill_at_cycle, "tests: SIGKILL this node before that cycle's observation");
  } else {
    app.add_option("--idle-timeout", idle, "seconds to wait for the next observation");
    app.add_option("--fault-kill-at-cycle", o.fault_kill_at_cycle, "tests: SIGKILL this node on that cycle's observation");
  }
  app.add_flag("--verbose", o.verbose, "log every cycle on stderr");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kNodeOk : kNodeBadInput;
  }
  try {
    o.scenario = scenario;
    o.methods_file = methods;
    o.result_file = result;
    o.domain_id = domain.empty() ? domain_id_from_environment() : parse_domain_id(domain, "--domain");
    if (!config.empty()) o.timeouts = load_timeouts(config);
    for (auto [v, field, flag] : {std::tuple{startup, &o.timeouts.startup_s, "--startup-timeout"},
                                  std::tuple{pred, &o.timeouts.prediction_deadline_s, "--prediction-deadline"},
                                  std::tuple{traj, &o.timeouts.trajectory_deadline_s, "--trajectory-deadline"},
                                  std::tuple{idle, &o.timeouts.idle_s, "--idle-timeout"}}) {
      if (v == -1) continue;
      if (!(v > 0)) throw std::invalid_argument(std::string(flag) + " must be > 0 s");
      *field = v;
    }
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return kNodeBadInput;
  }
  install_stop_handlers();
  switch (role) {
    case NodeRole::sim: return run_sim_node(o);
    case NodeRole::prediction: return run_prediction_node(o);
    case NodeRole::planner: return run_planner_node(o);
  }
  return kNodeBadInput;
}

}  // namespace uap::dds
