// What the three node implementations share (internal to uap_dds): typed endpoints, the exit
// status contract, method and scenario loading, the participant and the start-up waits, the cycle
// loop of the prediction and planner nodes, log lines.
#pragma once

#include "uap_dds/convert.hpp"
#include "uap_dds/msg/uap_msgsPubSubTypes.h"
#include "uap_dds/nodes.hpp"
#include "uap_dds/session.hpp"
#include "uap_scenario/io.hpp"
#include "uap_sim/methods.hpp"

#include <csignal>
#include <iostream>
#include <string>

namespace uap::dds::detail {

using ObservationWriter = Writer<uap_msgs::Observation, uap_msgs::ObservationPubSubType>;
using ObservationReader = Reader<uap_msgs::Observation, uap_msgs::ObservationPubSubType>;
using PredictionWriter = Writer<uap_msgs::PredictionSet, uap_msgs::PredictionSetPubSubType>;
using PredictionReader = Reader<uap_msgs::PredictionSet, uap_msgs::PredictionSetPubSubType>;
using TrajectoryWriter = Writer<uap_msgs::PlannedTrajectory, uap_msgs::PlannedTrajectoryPubSubType>;
using TrajectoryReader = Reader<uap_msgs::PlannedTrajectory, uap_msgs::PlannedTrajectoryPubSubType>;

/// The method of the options from the methods file. Throws std::runtime_error / invalid_argument.
inline sim::MethodSpec load_method(const NodeOptions& o) {
  const auto reg = sim::MethodRegistry::load(o.methods_file.empty() ? sim::MethodRegistry::default_file() : o.methods_file);
  return reg.spec(o.method);
}

/// The exit status contract of the nodes (NodeExit): an exception from `load` (options, method,
/// scenario) is bad input, one from `run` (the DDS loop) breaks the loop; either is printed as
/// "<me>: <what>" and handed to `failed(what, status)`. Otherwise the status `run` returns.
template <class Load, class Run, class Failed>
int run_node(const char* me, Load&& load, Run&& run, Failed&& failed) {
  int status = kNodeBadInput;
  try {
    load();
    status = kNodeFailed;
    return run();
  } catch (const std::exception& e) {
    std::cerr << me << ": " << e.what() << "\n";
    failed(e.what(), status);
    return status;
  }
}

template <class Load, class Run>
int run_node(const char* me, Load&& load, Run&& run) {
  return run_node(me, load, run, [](const char*, int) {});
}

/// What a prediction / planner node runs: its part of the method, built on the scenario (kept
/// here, as the instance may point into it) and the scenario's first planning problem.
struct MethodPart {
  MethodPart() = default;
  MethodPart(const MethodPart&) = delete;
  MethodPart& operator=(const MethodPart&) = delete;

  scenario::Scenario sc;
  sim::MethodContext context;  ///< planning_problem_id -1 when the scenario has none
  sim::MethodInstance inst;
};

/// Loads the method of the options, lets `leave_to_others` take out of its spec what the other
/// nodes do, reads the scenario and builds the rest into `part` (`planner`: the planner override).
template <class LeaveToOthers>
void build_part(MethodPart& part, const NodeOptions& o, LeaveToOthers&& leave_to_others, const std::string& planner = "") {
  sim::MethodSpec spec = load_method(o);
  part.sc = scenario::read_scenario(o.scenario);
  part.context = {&part.sc, o.scenario, part.sc.planning_problems.empty() ? -1 : part.sc.planning_problems.front().id};
  leave_to_others(spec);
  part.inst = sim::instantiate(spec, part.context, planner);
}

inline std::string why(WaitResult w) {
  switch (w) {
    case WaitResult::received: return "received";
    case WaitResult::timeout: return "timed out";
    case WaitResult::peer_gone: return "its sender left the domain (killed?)";
    case WaitResult::stopped: return "stopped by a signal";
  }
  return "?";
}

inline std::string seconds(double s) {
  std::string t = std::to_string(s);
  while (t.size() > 1 && t.back() == '0') t.pop_back();
  if (!t.empty() && t.back() == '.') t.pop_back();
  return t + " s";
}

/// The message of a start-up wait that did not end in a match.
inline void report_startup(const char* me, const std::string& what, int domain, double timeout_s, WaitResult w) {
  if (w == WaitResult::stopped) {
    std::cerr << me << ": stopped by a signal while waiting for " << what << " on domain " << domain << "\n";
  } else {
    std::cerr << me << ": no " << what << " on domain " << domain << " within " << seconds(timeout_s) << "\n";
  }
}

/// The participant of a node: on the options' domain (else the environment's), with the role's
/// fixed participant id.
inline Session open_session(const NodeOptions& o, NodeRole role) {
  return Session(o.domain_id >= 0 ? o.domain_id : domain_id_from_environment(), static_cast<int>(role), node_name(role));
}

/// Waits the start-up timeout for a peer of `endpoint` (`what` names it in the message); prints
/// why and returns false when none came.
[[nodiscard]] inline bool wait_for_peer(Matching& endpoint, const Session& session, const NodeOptions& o, const char* me,
                                        const std::string& what) {
  const WaitResult w = endpoint.wait_matched(1, o.timeouts.startup_s);
  if (w != WaitResult::received) report_startup(me, what, session.domain_id(), o.timeouts.startup_s, w);
  return w == WaitResult::received;
}

/// Waits for an observation newer than `last_cycle` (or the final one) on behalf of a
/// prediction / planner node. Returns kNodeOk with `finished` set at the end of the run, -1 with
/// `msg` filled for a new cycle, or an exit status after printing why.
inline int next_observation(ObservationReader& reader, const NodeOptions& o, const char* me, int last_cycle,
                            uap_msgs::Observation& msg, bool& finished) {
  finished = false;
  const WaitResult w = reader.wait([&](const uap_msgs::Observation& m) { return m.finished() || m.cycle() > last_cycle; },
                                   o.timeouts.idle_s, msg);
  if (w == WaitResult::received) {
    if (msg.finished()) {
      finished = true;
      if (o.verbose) std::cerr << me << ": run finished (" << msg.message() << ")\n";
      return kNodeOk;
    }
    return -1;
  }
  if (w == WaitResult::timeout) {
    std::cerr << me << ": no observation from uap_sim_node within " << seconds(o.timeouts.idle_s) << " after cycle "
              << last_cycle << " (idle timeout); exiting\n";
  } else if (w == WaitResult::peer_gone) {
    std::cerr << me << ": uap_sim_node left the domain after cycle " << last_cycle
              << " before the run finished (killed?); exiting\n";
  } else {
    std::cerr << me << ": stopped by a signal after cycle " << last_cycle << "\n";
  }
  return kNodeFailed;
}

/// The cycles of a prediction / planner node whose own writer has matched downstream: subscribes
/// to the observations only now (which tells the simulator that this node's output can flow),
/// waits for uap_sim_node, then hands `on_cycle` each new cycle's input (once the fault injection
/// had its look) until the run finishes. Returns the exit status (kNodeOk at the end of the run).
template <class OnCycle>
int follow_cycles(Session& session, const NodeOptions& o, const char* me, OnCycle&& on_cycle) {
  ObservationReader obs(session, kObservationTopic);
  if (!wait_for_peer(obs, session, o, me, std::string("uap_sim_node publishing ") + kObservationTopic)) return kNodeFailed;
  int last_cycle = -1;
  for (;;) {
    uap_msgs::Observation msg;
    bool finished = false;
    const int rc = next_observation(obs, o, me, last_cycle, msg, finished);
    if (rc >= 0) return rc;
    if (o.fault_kill_at_cycle >= 0 && msg.cycle() >= o.fault_kill_at_cycle) {
      std::cerr << me << ": fault injection: SIGKILL at cycle " << msg.cycle() << "\n";
      std::raise(SIGKILL);
    }
    const CycleInput in = from_msg(msg);
    last_cycle = in.cycle;
    on_cycle(in);
  }
}

}  // namespace uap::dds::detail
