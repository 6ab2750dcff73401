// Perception limits: sensor range, occlusion (line of sight from the ego to an obstacle's corners,
// blocked by other obstacles' and static obstacles' footprints) and Gaussian position noise. Keeps
// the observed history of every obstacle, with gaps where it was not seen (DESIGN §7).
#pragma once

#include "uap_core/geometry.hpp"
#include "uap_core/obstacle_type.hpp"
#include "uap_core/prediction.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace uap::sim {

struct PerceptionConfig {
  std::string name = "ideal";
  double sensor_range_m = 0.0;   ///< 0 = unlimited
  bool occlusion = false;        ///< line-of-sight occlusion by other obstacles' footprints
  int min_visible_corners = 1;   ///< an obstacle is seen when at least this many corners are visible
  double noise_sigma_m = 0.0;    ///< σ of the Gaussian noise on observed x and y [m]
  std::uint64_t seed = 1;        ///< noise seed (mixed with the scenario id by the simulator)
  int history_steps = 30;        ///< length of the observed history handed to the predictor (incl. now)
};

/// Loads preset `name` from a perception YAML file (config/perception.yaml format). Throws
/// std::runtime_error naming the file and the preset.
[[nodiscard]] PerceptionConfig load_perception_preset(const std::filesystem::path& file, const std::string& name);
/// Loads preset `name` from the default file (see default_config_path("perception.yaml")).
[[nodiscard]] PerceptionConfig perception_preset(const std::string& name);
/// Names of the presets in a file, in file order.
[[nodiscard]] std::vector<std::string> perception_preset_names(const std::filesystem::path& file);

/// Ground truth of one obstacle at one step, as the perception sees the world.
struct WorldObstacle {
  int id = -1;
  core::ObstacleType type = core::ObstacleType::unknown;
  bool is_static = false;
  core::State state;           ///< centre state (t_s is the step's time)
  double length_m = 0.0;
  double width_m = 0.0;
};

/// Stateful perception over one scenario run: call `observe` once per step, in order.
class Perception {
 public:
  explicit Perception(PerceptionConfig config);

  /// Which of `world` the ego at `ego` sees at this step (indices into `world`), without noise.
  [[nodiscard]] std::vector<std::size_t> visible(const core::State& ego, const std::vector<WorldObstacle>& world) const;

  /// Updates the histories with this step's visibility and returns the obstacles seen now, each
  /// with its observed history (oldest first, the last entry is this step; gaps observed = false).
  /// Static obstacles are observed like dynamic ones.
  std::vector<core::ObservedObstacle> observe(int step, const core::State& ego,
                                              const std::vector<WorldObstacle>& world);

  [[nodiscard]] const PerceptionConfig& config() const { return config_; }

 private:
  PerceptionConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  struct Track {
    core::ObstacleType type = core::ObstacleType::unknown;
    double length_m = 0.0;
    double width_m = 0.0;
    std::vector<core::ObservedSample> history;  // ring-free: trimmed to history_steps
  };
  std::map<int, Track> tracks_;
};

/// Does the segment a-b cross the inside of the box? (Touching the boundary does not block.)
[[nodiscard]] bool segment_blocked_by_box(const core::Vec2& a, const core::Vec2& b, const core::OrientedBox& box);

}  // namespace uap::sim
