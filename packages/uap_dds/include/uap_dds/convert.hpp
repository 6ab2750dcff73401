// Conversions between the uap_core contracts and the IDL types of uap_msgs.idl. Every double is
// copied as it is (CDR carries IEEE 754), so a round trip is exact. The from_msg functions check
// what a peer sent and throw MessageError naming the message, the field and the problem.
#pragma once

#include "uap_core/geometry.hpp"
#include "uap_core/planner.hpp"
#include "uap_core/prediction.hpp"
#include "uap_dds/msg/uap_msgs.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace uap::dds {

/// A message that cannot be turned back into the uap_core type (sizes that do not match, an enum
/// value out of range).
class MessageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[nodiscard]] uap_msgs::VehicleState to_msg(const core::State& s);
[[nodiscard]] core::State from_msg(const uap_msgs::VehicleState& m);

[[nodiscard]] uap_msgs::ObservedSample to_msg(const core::ObservedSample& s);
[[nodiscard]] core::ObservedSample from_msg(const uap_msgs::ObservedSample& m);

[[nodiscard]] uap_msgs::ObservedObstacle to_msg(const core::ObservedObstacle& o);
[[nodiscard]] core::ObservedObstacle from_msg(const uap_msgs::ObservedObstacle& m);

/// One cycle's observation: the ego state and the perceived obstacles.
struct CycleInput {
  int cycle = 0;
  int step = 0;
  double t0_s = 0.0;
  int horizon_steps = 30;
  double dt_s = 0.1;
  core::State ego;
  std::vector<core::ObservedObstacle> obstacles;
};
[[nodiscard]] uap_msgs::Observation to_msg(const CycleInput& in);
[[nodiscard]] CycleInput from_msg(const uap_msgs::Observation& m);

[[nodiscard]] uap_msgs::ObstaclePrediction to_msg(const core::ObstaclePrediction& p);
[[nodiscard]] core::ObstaclePrediction from_msg(const uap_msgs::ObstaclePrediction& m);

/// The PredictionSet (with age_s) of a cycle.
[[nodiscard]] uap_msgs::PredictionSet to_msg(const core::PredictionSet& p, int cycle, int step);
[[nodiscard]] core::PredictionSet from_msg(const uap_msgs::PredictionSet& m);

/// What the planner sends back: PlanResult without candidates, plus the risk of the chosen plan
/// against the prediction it used (for the risk (prediction) curve) and how old that prediction was.
struct CycleOutput {
  int cycle = 0;
  int step = 0;
  core::PlanStatus status = core::PlanStatus::ok;
  std::string reason;
  std::string error;  ///< non-empty when the planner threw
  core::Trajectory trajectory;
  core::PlanTimings timings;
  bool has_risk = false;
  double risk_prediction = -1.0;
  bool prediction_aged = false;
  double prediction_age_s = 0.0;
};
[[nodiscard]] uap_msgs::PlannedTrajectory to_msg(const CycleOutput& out);
[[nodiscard]] CycleOutput from_msg(const uap_msgs::PlannedTrajectory& m);

}  // namespace uap::dds
