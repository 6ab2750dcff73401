// What the three node implementations share (internal to uap_dds): typed endpoints, method and
// scenario loading, log lines.
#pragma once

#include "uap_dds/convert.hpp"
#include "uap_dds/msg/uap_msgsPubSubTypes.h"
#include "uap_dds/nodes.hpp"
#include "uap_dds/session.hpp"
#include "uap_sim/methods.hpp"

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

}  // namespace uap::dds::detail
