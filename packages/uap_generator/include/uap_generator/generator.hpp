// The scenario generator (`uap generate`): highways (2-4 lanes, straight or curved), on-ramp merges,
// 4-way intersections and T-junctions with IDM + MOBIL traffic carrying the three uncertainties
// (SAU: control noise; LAU: route, lane-change and speed choices; EU: rare behaviours, flagged),
// a witness ego driven by the same traffic model whose trajectory becomes the solution file and
// whose path sets the goal, written as CommonRoad 2020a. Deterministic by seed.
#pragma once

#include "uap_scenario/model.hpp"
#include "uap_generator/solution.hpp"

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace uap::generator {

enum class ScenarioKind { highway, merge, intersection, tjunction };
[[nodiscard]] std::string_view to_string(ScenarioKind k);
/// Throws std::invalid_argument naming the kind and the valid ones.
[[nodiscard]] ScenarioKind parse_kind(std::string_view s);
/// "highway,merge" -> kinds; empty -> all four.
[[nodiscard]] std::vector<ScenarioKind> parse_kinds(const std::string& comma_list);

/// Every parameter of the generator; documented (with units) in config/generator.yaml, whose values
/// equal these defaults (a test checks).
struct GeneratorConfig {
  // time and goal
  int goal_step_min = 50;               ///< earliest step the witness's goal is taken at
  int goal_step_max = 90;               ///< latest
  int junction_goal_step_max = 120;     ///< latest at intersections / T-junctions, where the goal lies
                                        ///< past the junction and the witness may have to yield first
  int goal_window_before_steps = 15;    ///< goal time interval starts this many steps before
  int goal_window_after_steps = 15;     ///< ... and ends this many steps after
  int recorded_extra_steps = 25;        ///< traffic recorded this long after the goal interval
  double goal_length_min_m = 8.0;       ///< goal rectangle length: clamp(goal_length_per_mps * v, min, max)
  double goal_length_max_m = 24.0;
  double goal_length_per_mps = 1.0;     ///< [s]
  double goal_velocity_probability = 0.5;  ///< chance that the goal also has a velocity interval
  double goal_velocity_halfwidth_mps = 4.0;
  // road
  double lane_width_m = 3.5;
  int highway_lanes_min = 2;
  int highway_lanes_max = 4;
  double highway_length_m = 420.0;
  double highway_curved_probability = 0.5;
  double highway_radius_min_m = 300.0;
  double highway_radius_max_m = 800.0;
  int merge_main_lanes_min = 1;
  int merge_main_lanes_max = 2;
  double merge_ramp_length_m = 120.0;   ///< curved ramp before the acceleration lane
  double merge_ramp_offset_m = 22.0;    ///< lateral offset of the ramp's start from the main road
  double merge_accel_length_m = 150.0;  ///< acceleration lane
  double urban_arm_length_m = 80.0;
  double junction_half_size_m = 10.0;   ///< half side of the junction box
  // traffic
  double highway_speed_min_mps = 22.0;
  double highway_speed_max_mps = 32.0;
  double urban_speed_min_mps = 8.0;
  double urban_speed_max_mps = 13.0;
  double highway_density_veh_per_km = 18.0;  ///< per lane, at the start
  double urban_density_veh_per_km = 28.0;
  double inflow_veh_per_s = 0.25;             ///< per entry lane
  double truck_share = 0.12;                  ///< highways and merges only
  double lateral_accel_max_mps2 = 2.5;        ///< curve speed limit sqrt(a / |kappa|)
  // IDM
  double idm_headway_min_s = 1.0;
  double idm_headway_max_s = 1.8;
  double idm_min_gap_m = 2.0;
  double idm_accel_min_mps2 = 1.0;
  double idm_accel_max_mps2 = 2.0;
  double idm_comfort_decel_mps2 = 2.0;
  double max_brake_mps2 = 9.0;
  // MOBIL
  double mobil_politeness = 0.3;
  double mobil_threshold_mps2 = 0.2;
  double mobil_safe_decel_mps2 = 3.0;
  double keep_right_bias_mps2 = 0.1;
  double lane_change_duration_s = 4.0;
  double lane_choice_probability = 0.3;       ///< LAU: a vehicle wants a random other lane
  // junctions
  double turn_left_probability = 0.3;
  double turn_right_probability = 0.3;
  double junction_request_distance_m = 45.0;  ///< a vehicle asks for the junction this far before it
  // junction conflicts: priority not given (off by default; config/trials/generator_conflicts.yaml)
  /// Chance that a vehicle whose connector conflicts with the witness's takes the junction though
  /// the witness holds it; the witness then yields (stops at its stop line).
  double priority_violation_probability = 0.0;
  /// The violator goes when the witness, still before its stop line, could just stop there with
  /// this deceleration, plus a margin drawn per violator in [min, max].
  double violation_witness_decel_mps2 = 5.0;
  double violation_margin_min_m = 1.0;
  double violation_margin_max_m = 8.0;
  double violation_accel_mps2 = 3.0;      ///< the violator's acceleration once it goes
  double violation_max_distance_m = 12.0; ///< only from this close to its own stop line
  // junction conflict: a turn across the witness's path without yielding (off by default;
  // config/trials/generator_turns_across.yaml)
  /// Chance that a turning vehicle whose connector conflicts with the witness's keeps its speed to
  /// its stop line and turns though the witness holds the junction; the witness, which knows, yields.
  double turn_across_probability = 0.0;
  /// It turns when its time to its stop line is within this of the witness's, and the witness could
  /// still stop at its own with `violation_witness_decel_mps2` [s].
  double turn_across_time_window_s = 2.0;
  /// It keeps its speed while it could still stop at its stop line with this deceleration; if its
  /// moment has not come by then, it yields like everyone else [m/s^2].
  double turn_across_yield_decel_mps2 = 3.0;
  double turn_across_min_speed_mps = 4.0;  ///< and only at this speed or faster (a queue's slow start is no turn at speed)
  /// Chance per junction scenario that such a vehicle is placed: on an approach whose turn
  /// conflicts with the witness's connector, as far before its stop line as it drives in the
  /// witness's time to its own (it turns across whatever `turn_across_probability` is).
  double turn_across_place_probability = 0.0;
  // parallel-road conflict: a cut-in into the witness's gap (off by default; config/trials/generator_cut_ins.yaml)
  /// Chance per highway / merge scenario that a vehicle beside the witness, a little ahead of it,
  /// changes into the witness's lane in front of it and brakes there; the witness follows by IDM.
  double gap_cut_in_probability = 0.0;
  /// Early, while the ego (which starts as the witness) is still close to where the witness is: the
  /// traffic is replayed, so a cut-in long after the start happens wherever the witness then is.
  int gap_cut_in_earliest_step = 5;      ///< not before this step; the first chance after a step drawn in [earliest, latest]
  int gap_cut_in_latest_step = 20;       ///< [step]
  double gap_cut_in_gap_min_m = 2.0;     ///< the cutter's rear this far ahead of the witness's front, at least ...
  double gap_cut_in_gap_max_m = 8.0;     ///< ... and at most, when it starts [m]
  double gap_cut_in_max_dv_mps = 4.0;    ///< |cutter speed - witness speed| at most this when it starts [m/s]
  double gap_cut_in_duration_s = 2.0;    ///< its lane change [s]
  double gap_cut_in_brake_mps2 = 6.0;    ///< from halfway through the change it brakes this hard ... [m/s^2]
  double gap_cut_in_brake_s = 2.0;       ///< ... for this long [s]
  // SAU
  double accel_noise_sigma_mps2 = 0.3;
  double lateral_noise_sigma_m = 0.03;
  double lateral_noise_max_m = 0.15;
  // LAU speed choices
  double speed_change_rate_per_s = 0.03;      ///< brake / accelerate episodes (new desired speed)
  double speed_change_max_mps = 6.0;
  // EU rare behaviours (flagged in the manifest so the training split can exclude them)
  double rare_behaviour_rate = 0.04;          ///< chance per vehicle (not the witness)
  double hard_brake_decel_mps2 = 7.0;
  double hard_brake_duration_s = 1.5;
  double cut_in_duration_s = 2.0;
  double cut_in_min_gap_m = 3.0;
  double stop_and_go_stop_s = 3.0;
  // generation
  int max_attempts = 40;
  /// Only vehicles that come this close to the witness (centre distance, at some recorded step) are
  /// written; 0 writes every vehicle. Far vehicles never interact with the ego and only grow the files.
  double keep_radius_m = 90.0;
  /// The epistemic shift (a config file's `test_split:` map): keys of this config, by their YAML
  /// names, that take these values for the scenarios of a dataset's test split only
  /// (generate_dataset); the training and validation splits keep the values above. Empty (the
  /// default): every split is drawn alike.
  std::map<std::string, double> test_split_overrides;
};

/// Reads a generator YAML file (config/generator.yaml format). Unknown keys, wrong types and values
/// out of range (in the main map or in `test_split:`) are errors naming the file and the key.
[[nodiscard]] GeneratorConfig load_generator_config(const std::filesystem::path& file);

/// `c` with its test_split_overrides applied (and none left): what the test split is drawn with.
/// Throws std::invalid_argument for an unknown key, a non-integer value of an integer key, or a
/// result out of range.
[[nodiscard]] GeneratorConfig test_split_config(const GeneratorConfig& c);

struct RareEvent {
  int obstacle_id = -1;
  std::string behaviour;  ///< hard_brake | late_cut_in | stop_and_go
  int step = 0;
};

struct GeneratedScenario {
  scenario::Scenario scenario;
  Solution solution;
  ScenarioKind kind = ScenarioKind::highway;
  std::uint64_t seed = 0;
  int attempts = 1;  ///< tries until the traffic passed the checks
  std::vector<RareEvent> rare;
  /// Interactions with the witness that are part of the ordinary traffic (trained on, not held
  /// out): "priority_violation" (obstacle id, the step it went).
  std::vector<RareEvent> conflicts;
};

/// One scenario; retries with derived seeds until the recorded traffic has no overlap, stays on the
/// road and the witness reaches its goal. Throws std::runtime_error after max_attempts.
[[nodiscard]] GeneratedScenario generate_scenario(ScenarioKind kind, std::uint64_t seed, const std::string& benchmark_id,
                                                  const GeneratorConfig& config = {});

/// The benchmark id of the index-th generated scenario of a kind: ZAM_UAP<Kind>-<index>_1_T-1.
[[nodiscard]] std::string generated_benchmark_id(ScenarioKind kind, int index);

struct DatasetRequest {
  std::filesystem::path out;
  int count = 20;
  std::uint64_t seed = 1;
  std::vector<ScenarioKind> kinds;  ///< empty = all
  int jobs = 1;                     ///< worker processes
  GeneratorConfig config;
};

struct DatasetEntry {
  std::string file;
  ScenarioKind kind = ScenarioKind::highway;
  std::uint64_t seed = 0;
  std::string split;  ///< train | validation | test
  int attempts = 0;
  std::vector<RareEvent> rare;
};

/// Writes `count` scenarios + solutions, `split.json` (3:1:1 train / validation / test) and
/// `manifest.csv` (file, kind, seed, split, attempts, rare behaviours). Returns the entries.
std::vector<DatasetEntry> generate_dataset(const DatasetRequest& request, std::ostream* progress);

/// The split of index i of n (3:1:1 after a seeded shuffle).
[[nodiscard]] std::vector<std::string> dataset_splits(int n, std::uint64_t seed);

}  // namespace uap::generator
