// Prediction datasets from CommonRoad scenarios (no LibTorch here): one sample per obstacle and
// time step (with a stride), history + social grid + map raster (features.hpp), the future in the
// agent frame with its mask; a binary cache so a dataset is built once; the generator's split.
#pragma once

#include "uap_prediction/features.hpp"
#include "uap_scenario/model.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace uap::prediction {

struct DatasetConfig {
  FeatureConfig features;
  int stride_steps = 10;       ///< one sample every this many steps per obstacle
  int min_history_steps = 5;   ///< points of recorded history (incl. now) a target needs
  int min_future_steps = 10;   ///< recorded future steps a sample needs (the rest is masked)
  int max_samples = 0;         ///< > 0: keep at most this many (evenly spaced, deterministic)
  [[nodiscard]] std::string fingerprint() const;
  void validate() const;  ///< throws std::invalid_argument
};

/// Samples in flat arrays (row-major), ready to batch.
struct Dataset {
  FeatureConfig features;
  std::size_t size() const { return step.size(); }
  std::vector<float> history;      ///< n x H x 3 (features.hpp layout)
  std::vector<float> future;       ///< n x T x 2, agent frame [m]
  std::vector<float> future_mask;  ///< n x T (1 = recorded)
  std::vector<std::uint8_t> map;   ///< n x P x P, raster value * 254
  std::vector<std::int32_t> nb_offset{0};  ///< n + 1 offsets into nb_cell
  std::vector<std::int32_t> nb_cell;       ///< grid cell of each neighbour
  std::vector<float> nb_history;           ///< neighbours x H x 3
  std::vector<std::int32_t> scenario;      ///< index of the source scenario
  std::vector<std::int32_t> obstacle_id;
  std::vector<std::int32_t> step;

  /// Appends one encoded sample.
  void add(const AgentFeatures& f, const std::vector<float>& future_xy, const std::vector<float>& mask,
           int scenario_index, int obstacle, int time_step);
  /// Keeps the samples at `index` (in that order; repeats allowed, as bootstrap resampling needs).
  [[nodiscard]] Dataset subset(const std::vector<std::size_t>& index) const;
};

/// Obstacles of a scenario not to use as targets (rare behaviours held out), by obstacle id.
using HeldOut = std::set<int>;

/// Samples of one scenario (appended to `out`, tagged with `scenario_index`).
void add_scenario_samples(const scenario::Scenario& s, int scenario_index, const DatasetConfig& config,
                          const HeldOut& held_out, Dataset& out);

/// The generator's split.json (train / validation / test lists) and manifest.csv (rare behaviours).
struct ScenarioSplit {
  std::vector<std::filesystem::path> train, validation, test;
  /// file name -> obstacle ids with a rare behaviour (from manifest.csv; empty when absent)
  std::vector<std::pair<std::string, HeldOut>> rare;
  [[nodiscard]] HeldOut rare_of(const std::filesystem::path& file) const;
};
/// Reads DIR/split.json (and DIR/manifest.csv when present). Throws std::runtime_error naming the file.
[[nodiscard]] ScenarioSplit read_split(const std::filesystem::path& dir);

/// Scenario files from a folder (every *.xml that is not a *.solution.xml, sorted), a split name
/// "DIR:train|validation|test", or a text file listing one path per line. Throws naming the input.
[[nodiscard]] std::vector<std::filesystem::path> resolve_scenarios(const std::string& spec);

using ProgressFn = std::function<void(std::size_t done, std::size_t total)>;

/// Builds a dataset from files (read with uap_scenario; rare behaviours of `split` held out when
/// `hold_out_rare`). Throws naming the file that could not be read.
[[nodiscard]] Dataset build_dataset(const std::vector<std::filesystem::path>& files, const DatasetConfig& config,
                                    const ScenarioSplit* split, bool hold_out_rare, const ProgressFn& progress = {});

/// Binary cache. save: atomic. load: throws std::runtime_error naming the file when it is missing,
/// truncated, of another format version or built with other feature sizes than `expected`.
void save_dataset(const Dataset& d, const std::filesystem::path& file);
[[nodiscard]] Dataset load_dataset(const std::filesystem::path& file, const FeatureConfig& expected);

/// Loads the cache at `cache_file` when present, else builds and saves it. The cache name should
/// carry a key of the config and the files (cache_key).
[[nodiscard]] Dataset cached_dataset(const std::vector<std::filesystem::path>& files, const DatasetConfig& config,
                                     const ScenarioSplit* split, bool hold_out_rare,
                                     const std::filesystem::path& cache_file, const ProgressFn& progress = {});
/// A 16-hex-digit key of the config, the file names and sizes.
[[nodiscard]] std::string cache_key(const std::vector<std::filesystem::path>& files, const DatasetConfig& config,
                                    bool hold_out_rare);

}  // namespace uap::prediction
