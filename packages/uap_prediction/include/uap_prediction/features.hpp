// Network inputs (no LibTorch here): the agent-centred, heading-aligned frame, the encoding of one
// target's history, its 13 x 3 social grid of neighbour histories and its rasterised local map.
// Training (datasets) and inference (NetworkPredictor) both go through encode_agent, so they see
// identical features.
#pragma once

#include "uap_core/prediction.hpp"
#include "uap_scenario/model.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace uap::prediction {

/// The step of every feature and prediction [s]: the networks work at 0.1 s.
inline constexpr double kFeatureStepS = 0.1;

/// Sizes of the inputs; they must match between a dataset and the network trained on it.
struct FeatureConfig {
  int history_steps = 30;        ///< points of history including now (3 s at 0.1 s)
  int future_steps = 30;         ///< prediction horizon [steps] (3.0 s; at most 50 = 5 s)
  int grid_lon = 13;             ///< social grid cells along the target's heading
  int grid_lat = 3;              ///< social grid cells across it
  double grid_cell_m = 6.0;      ///< edge of one square social cell [m]
  int map_px = 32;               ///< map raster edge [px]
  double map_res_m = 1.5;        ///< raster resolution [m/px]
  double map_ahead_m = 36.0;     ///< raster extent ahead of the target [m] (behind: map_px*res - ahead)
  double position_scale_m = 10.0;  ///< inputs are divided by this (keeps them O(1))
  /// History channels: false = (x, y, valid); true = (x, y, vx, vy, ax, ay, valid), the velocity
  /// and acceleration finite differences of the positions (the paper's inputs).
  bool kinematics = false;

  [[nodiscard]] int grid_cells() const { return grid_lon * grid_lat; }
  /// Floats per history step: 3, or 7 with kinematics.
  [[nodiscard]] int history_channels() const { return kinematics ? 7 : 3; }
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
  /// A stable text of every field (dataset cache key, model files).
  [[nodiscard]] std::string fingerprint() const;
};

/// Pose of the agent frame: the target's position and heading now. to_local / to_world round-trip.
struct AgentFrame {
  core::Vec2 origin = core::Vec2::Zero();
  double yaw = 0.0;
  [[nodiscard]] core::Vec2 to_local(const core::Vec2& world) const;
  [[nodiscard]] core::Vec2 to_world(const core::Vec2& local) const;
  /// Rotation local -> world (R); a local covariance S becomes R S R^T in the world.
  [[nodiscard]] core::Mat2 rotation() const;
  [[nodiscard]] core::Mat2 cov_to_world(const core::Mat2& local) const;
};

/// Boundary segments of a lanelet network, each with its raster value: a bound with no adjacent
/// lanelet on its side is a road boundary (1.0), a shared bound is a lane marking (0.5).
struct MapSegments {
  std::vector<core::Vec2> a, b;
  std::vector<float> value;
  static MapSegments from_scenario(const scenario::Scenario& s);
};

/// The encoded inputs of one target (all float, row-major):
///  history   [history_steps][history_channels()]  (x, y, valid) in the agent frame / position_scale,
///            oldest first; missing early points repeat the earliest observed one (valid = 0).
///            With kinematics (x, y, vx, vy, ax, ay, valid): v_i = (p_i - p_{i-1}) / dt and
///            a_i = (v_i - v_{i-1}) / dt (dt = kFeatureStepS, still / position_scale), each 0
///            where it would need a point that is unobserved or before the window
///  neighbours: for each occupied grid cell, its index and the neighbour's history in the same layout
///  map       [map_px][map_px]  row = longitudinal (ahead first), column = lateral (left first)
struct AgentFeatures {
  std::vector<float> history;
  std::vector<int> neighbour_cells;
  std::vector<float> neighbour_histories;  ///< neighbour_cells.size() x history_steps x history_channels()
  std::vector<float> map;
  AgentFrame frame;
};

/// Encodes observed[target] (its latest observed sample is "now"; histories are matched by step
/// numbers). Neighbours: every other obstacle observed now inside the grid window (one per cell,
/// the nearest to the cell centre). Throws std::invalid_argument when the target has no observed
/// sample or a non-finite state.
[[nodiscard]] AgentFeatures encode_agent(const std::vector<core::ObservedObstacle>& observed, std::size_t target,
                                         const MapSegments& map, const FeatureConfig& config);

/// Rasterises the map around a frame (exposed for tests).
void rasterise_map(const MapSegments& map, const AgentFrame& frame, const FeatureConfig& config,
                   std::vector<float>& out);

/// The obstacles of a recorded scenario as the ego would see them with perfect perception at
/// `step`: every dynamic obstacle with a state at `step`, its history over the last
/// `history_steps` steps (unobserved where the recording has no state).
[[nodiscard]] std::vector<core::ObservedObstacle> observe_recorded(const scenario::Scenario& s, int step,
                                                                   int history_steps);

}  // namespace uap::prediction
