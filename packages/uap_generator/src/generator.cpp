// Scenario generation: road + traffic + witness -> validated CommonRoad scenario and solution;
// datasets with a 3:1:1 split and a manifest of rare behaviours.
#include "uap_generator/generator.hpp"

#include "gen_internal.hpp"
#include "uap_core/enum_names.hpp"
#include "uap_core/parallel.hpp"
#include "uap_core/occupancy.hpp"
#include "uap_core/yaml_file.hpp"
#include "uap_scenario/io.hpp"
#include "uap_core/atomic_file.hpp"
#include "uap_core/collision.hpp"
#include "uap_core/progress.hpp"

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <numbers>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>

namespace uap::generator {
using core::Vec2;

namespace {
constexpr core::EnumName<ScenarioKind> kKindNames[] = {{ScenarioKind::highway, "highway"},
                                                       {ScenarioKind::merge, "merge"},
                                                       {ScenarioKind::intersection, "intersection"},
                                                       {ScenarioKind::tjunction, "tjunction"}};
}  // namespace

std::string_view to_string(ScenarioKind k) { return core::enum_name(kKindNames, k, "highway"); }

ScenarioKind parse_kind(std::string_view s) {
  if (const auto k = core::enum_from_name(kKindNames, s)) return *k;
  throw std::invalid_argument("unknown scenario kind '" + std::string(s) + "' (valid: " + core::enum_names_list(kKindNames) +
                              ")");
}

std::vector<ScenarioKind> parse_kinds(const std::string& list) {
  std::vector<ScenarioKind> out;
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');) {
    item.erase(0, item.find_first_not_of(' '));
    item.erase(item.find_last_not_of(' ') + 1);
    if (!item.empty()) out.push_back(parse_kind(item));
  }
  if (out.empty()) out = {ScenarioKind::highway, ScenarioKind::merge, ScenarioKind::intersection, ScenarioKind::tjunction};
  return out;
}

namespace {

struct Field {
  const char* name;
  double* d;
  int* i;
};

std::vector<Field> fields(GeneratorConfig& c) {
  return {
      {"goal_step_min", nullptr, &c.goal_step_min},
      {"goal_step_max", nullptr, &c.goal_step_max},
      {"goal_window_before_steps", nullptr, &c.goal_window_before_steps},
      {"goal_window_after_steps", nullptr, &c.goal_window_after_steps},
      {"recorded_extra_steps", nullptr, &c.recorded_extra_steps},
      {"goal_length_min_m", &c.goal_length_min_m, nullptr},
      {"goal_length_max_m", &c.goal_length_max_m, nullptr},
      {"goal_length_per_mps", &c.goal_length_per_mps, nullptr},
      {"goal_velocity_probability", &c.goal_velocity_probability, nullptr},
      {"goal_velocity_halfwidth_mps", &c.goal_velocity_halfwidth_mps, nullptr},
      {"lane_width_m", &c.lane_width_m, nullptr},
      {"highway_lanes_min", nullptr, &c.highway_lanes_min},
      {"highway_lanes_max", nullptr, &c.highway_lanes_max},
      {"highway_length_m", &c.highway_length_m, nullptr},
      {"highway_curved_probability", &c.highway_curved_probability, nullptr},
      {"highway_radius_min_m", &c.highway_radius_min_m, nullptr},
      {"highway_radius_max_m", &c.highway_radius_max_m, nullptr},
      {"merge_main_lanes_min", nullptr, &c.merge_main_lanes_min},
      {"merge_main_lanes_max", nullptr, &c.merge_main_lanes_max},
      {"merge_ramp_length_m", &c.merge_ramp_length_m, nullptr},
      {"merge_ramp_offset_m", &c.merge_ramp_offset_m, nullptr},
      {"merge_accel_length_m", &c.merge_accel_length_m, nullptr},
      {"urban_arm_length_m", &c.urban_arm_length_m, nullptr},
      {"junction_half_size_m", &c.junction_half_size_m, nullptr},
      {"highway_speed_min_mps", &c.highway_speed_min_mps, nullptr},
      {"highway_speed_max_mps", &c.highway_speed_max_mps, nullptr},
      {"urban_speed_min_mps", &c.urban_speed_min_mps, nullptr},
      {"urban_speed_max_mps", &c.urban_speed_max_mps, nullptr},
      {"highway_density_veh_per_km", &c.highway_density_veh_per_km, nullptr},
      {"urban_density_veh_per_km", &c.urban_density_veh_per_km, nullptr},
      {"inflow_veh_per_s", &c.inflow_veh_per_s, nullptr},
      {"truck_share", &c.truck_share, nullptr},
      {"lateral_accel_max_mps2", &c.lateral_accel_max_mps2, nullptr},
      {"idm_headway_min_s", &c.idm_headway_min_s, nullptr},
      {"idm_headway_max_s", &c.idm_headway_max_s, nullptr},
      {"idm_min_gap_m", &c.idm_min_gap_m, nullptr},
      {"idm_accel_min_mps2", &c.idm_accel_min_mps2, nullptr},
      {"idm_accel_max_mps2", &c.idm_accel_max_mps2, nullptr},
      {"idm_comfort_decel_mps2", &c.idm_comfort_decel_mps2, nullptr},
      {"max_brake_mps2", &c.max_brake_mps2, nullptr},
      {"mobil_politeness", &c.mobil_politeness, nullptr},
      {"mobil_threshold_mps2", &c.mobil_threshold_mps2, nullptr},
      {"mobil_safe_decel_mps2", &c.mobil_safe_decel_mps2, nullptr},
      {"keep_right_bias_mps2", &c.keep_right_bias_mps2, nullptr},
      {"lane_change_duration_s", &c.lane_change_duration_s, nullptr},
      {"lane_choice_probability", &c.lane_choice_probability, nullptr},
      {"turn_left_probability", &c.turn_left_probability, nullptr},
      {"turn_right_probability", &c.turn_right_probability, nullptr},
      {"junction_request_distance_m", &c.junction_request_distance_m, nullptr},
      {"accel_noise_sigma_mps2", &c.accel_noise_sigma_mps2, nullptr},
      {"lateral_noise_sigma_m", &c.lateral_noise_sigma_m, nullptr},
      {"lateral_noise_max_m", &c.lateral_noise_max_m, nullptr},
      {"speed_change_rate_per_s", &c.speed_change_rate_per_s, nullptr},
      {"speed_change_max_mps", &c.speed_change_max_mps, nullptr},
      {"priority_violation_probability", &c.priority_violation_probability, nullptr},
      {"violation_witness_decel_mps2", &c.violation_witness_decel_mps2, nullptr},
      {"violation_margin_min_m", &c.violation_margin_min_m, nullptr},
      {"violation_margin_max_m", &c.violation_margin_max_m, nullptr},
      {"violation_accel_mps2", &c.violation_accel_mps2, nullptr},
      {"violation_max_distance_m", &c.violation_max_distance_m, nullptr},
      {"turn_across_probability", &c.turn_across_probability, nullptr},
      {"turn_across_time_window_s", &c.turn_across_time_window_s, nullptr},
      {"turn_across_yield_decel_mps2", &c.turn_across_yield_decel_mps2, nullptr},
      {"turn_across_min_speed_mps", &c.turn_across_min_speed_mps, nullptr},
      {"turn_across_place_probability", &c.turn_across_place_probability, nullptr},
      {"gap_cut_in_probability", &c.gap_cut_in_probability, nullptr},
      {"gap_cut_in_earliest_step", nullptr, &c.gap_cut_in_earliest_step},
      {"gap_cut_in_latest_step", nullptr, &c.gap_cut_in_latest_step},
      {"gap_cut_in_gap_min_m", &c.gap_cut_in_gap_min_m, nullptr},
      {"gap_cut_in_gap_max_m", &c.gap_cut_in_gap_max_m, nullptr},
      {"gap_cut_in_max_dv_mps", &c.gap_cut_in_max_dv_mps, nullptr},
      {"gap_cut_in_duration_s", &c.gap_cut_in_duration_s, nullptr},
      {"gap_cut_in_brake_mps2", &c.gap_cut_in_brake_mps2, nullptr},
      {"gap_cut_in_brake_s", &c.gap_cut_in_brake_s, nullptr},
      {"rare_behaviour_rate", &c.rare_behaviour_rate, nullptr},
      {"hard_brake_decel_mps2", &c.hard_brake_decel_mps2, nullptr},
      {"hard_brake_duration_s", &c.hard_brake_duration_s, nullptr},
      {"cut_in_duration_s", &c.cut_in_duration_s, nullptr},
      {"cut_in_min_gap_m", &c.cut_in_min_gap_m, nullptr},
      {"stop_and_go_stop_s", &c.stop_and_go_stop_s, nullptr},
      {"max_attempts", nullptr, &c.max_attempts},
      {"junction_goal_step_max", nullptr, &c.junction_goal_step_max},
      {"keep_radius_m", &c.keep_radius_m, nullptr},
  };
}

double round_to(double v, double q) { return std::round(v / q) * q; }

using core::Vec2;
using gen::Rng;
using gen::Track;

/// Do two footprints, each grown by `margin` [m] on every side, overlap? Bounding circles first.
bool grown_boxes_overlap(const core::OrientedBox& a, const core::OrientedBox& b, double margin) {
  const Vec2 d = b.center - a.center;
  const double ra = 0.5 * std::hypot(a.length, a.width) + margin, rb = 0.5 * std::hypot(b.length, b.width) + margin;
  if (d.squaredNorm() > (ra + rb) * (ra + rb)) return false;
  return core::boxes_overlap(core::BoxFrame::of(a, margin), core::BoxFrame::of(b, margin));
}

/// Why an attempt was rejected, or empty when it passed.
std::string validate(const gen::Road& road, const gen::Traffic& tr, int steps) {
  // The product's own drivable-area check, so generated traffic passes exactly what the loop checks.
  std::vector<core::Polygon2> polys;
  for (const auto& [id, l] : road.lanelets) polys.push_back(core::lanelet_polygon(l.left_bound, l.right_bound));
  const core::DrivableArea area(polys);
  std::vector<core::OrientedBox> boxes;
  std::vector<int> ids;
  for (int k = 0; k < steps; ++k) {
    boxes.clear();
    ids.clear();
    for (const Track& t : tr.tracks) {
      if (!t.alive_at(k)) continue;
      const auto i = static_cast<std::size_t>(k - t.spawn_step);
      core::State s;
      s.x = t.pos[i].x();
      s.y = t.pos[i].y();
      s.yaw = t.yaw[i];
      boxes.push_back(core::footprint(s, t.length, t.width));
      ids.push_back(t.id);
      if (!area.contains(boxes.back())) {
        char where[128];
        std::snprintf(where, sizeof where, " (%.2f, %.2f, yaw %.3f, path heading %.3f, %.1f x %.1f)", s.x, s.y, s.yaw,
                      t.path_heading[i], t.length, t.width);
        return "vehicle " + std::to_string(t.id) + " leaves the road at step " + std::to_string(k) + where;
      }
    }
    for (std::size_t a = 0; a < boxes.size(); ++a) {
      for (std::size_t b = a + 1; b < boxes.size(); ++b) {
        if (grown_boxes_overlap(boxes[a], boxes[b], 0.05)) {
          return "vehicles " + std::to_string(ids[a]) + " and " + std::to_string(ids[b]) + " overlap at step " + std::to_string(k);
        }
      }
    }
  }
  return {};
}

std::vector<std::string> tags_of(ScenarioKind k) {
  switch (k) {
    case ScenarioKind::highway: return {"highway", "multi_lane"};
    case ScenarioKind::merge: return {"highway", "merging_lanes"};
    case ScenarioKind::intersection: return {"urban", "intersection"};
    case ScenarioKind::tjunction: return {"urban", "intersection"};
  }
  return {};
}

scenario::ObstacleState obstacle_state(const Track& t, std::size_t i, int step) {
  scenario::ObstacleState s;
  s.time_step = step;
  s.position = Vec2(round_to(t.pos[i].x(), 1e-3), round_to(t.pos[i].y(), 1e-3));
  s.orientation = round_to(t.yaw[i], 1e-4);
  s.velocity = round_to(t.v[i], 1e-3);
  return s;
}

}  // namespace

namespace {

/// Throws std::runtime_error "WHERE: need ..." for values out of range.
void check_ranges(const GeneratorConfig& c, const std::string& file) {
  if (c.goal_step_min < c.goal_window_before_steps + 1 || c.goal_step_max < c.goal_step_min ||
      c.junction_goal_step_max < c.goal_step_min || c.max_attempts < 1 ||
      !(c.keep_radius_m >= 0.0)) {
    throw std::runtime_error(file + ": generator: need goal_window_before_steps < goal_step_min <= goal_step_max and junction_goal_step_max, max_attempts >= 1, keep_radius_m >= 0");
  }
  if (!(c.priority_violation_probability >= 0.0 && c.priority_violation_probability <= 1.0)) {
    throw std::runtime_error(file + ": generator: priority_violation_probability must lie in [0, 1], got " +
                             std::to_string(c.priority_violation_probability));
  }
  if (!(c.violation_margin_min_m <= c.violation_margin_max_m) || !(c.violation_witness_decel_mps2 > 0.0)) {
    throw std::runtime_error(file +
                             ": generator: need violation_margin_min_m <= violation_margin_max_m and "
                             "violation_witness_decel_mps2 > 0");
  }
  if (!(c.turn_across_probability >= 0.0 && c.turn_across_probability <= 1.0) ||
      !(c.turn_across_place_probability >= 0.0 && c.turn_across_place_probability <= 1.0) ||
      !(c.turn_across_time_window_s >= 0.0) || !(c.turn_across_yield_decel_mps2 > 0.0) || !(c.turn_across_min_speed_mps >= 0.0)) {
    throw std::runtime_error(file +
                             ": generator: need turn_across_probability and turn_across_place_probability in [0, 1], "
                             "turn_across_time_window_s >= 0, "
                             "turn_across_yield_decel_mps2 > 0 and turn_across_min_speed_mps >= 0");
  }
  if (!(c.gap_cut_in_probability >= 0.0 && c.gap_cut_in_probability <= 1.0)) {
    throw std::runtime_error(file + ": generator: gap_cut_in_probability must lie in [0, 1], got " +
                             std::to_string(c.gap_cut_in_probability));
  }
  if (c.gap_cut_in_earliest_step < 0 || c.gap_cut_in_latest_step < c.gap_cut_in_earliest_step ||
      !(c.gap_cut_in_gap_min_m >= 0.0 && c.gap_cut_in_gap_min_m <= c.gap_cut_in_gap_max_m) ||
      !(c.gap_cut_in_max_dv_mps >= 0.0) || !(c.gap_cut_in_duration_s > 0.0) || !(c.gap_cut_in_brake_mps2 >= 0.0) ||
      !(c.gap_cut_in_brake_s >= 0.0)) {
    throw std::runtime_error(file +
                             ": generator: need 0 <= gap_cut_in_earliest_step <= gap_cut_in_latest_step, "
                             "0 <= gap_cut_in_gap_min_m <= gap_cut_in_gap_max_m, gap_cut_in_duration_s > 0 and "
                             "gap_cut_in_max_dv_mps, gap_cut_in_brake_mps2, gap_cut_in_brake_s >= 0");
  }
}

}  // namespace

GeneratorConfig test_split_config(const GeneratorConfig& c) {
  GeneratorConfig t = c;
  t.test_split_overrides.clear();
  auto fs = fields(t);
  for (const auto& [key, value] : c.test_split_overrides) {
    const auto it = std::find_if(fs.begin(), fs.end(), [&](const Field& f) { return key == f.name; });
    if (it == fs.end()) throw std::invalid_argument("generator: test_split: unknown key '" + key + "'");
    if (it->d != nullptr) {
      *it->d = value;
    } else {
      if (!(std::isfinite(value) && value == std::round(value))) {
        throw std::invalid_argument("generator: test_split: key '" + key + "' needs an integer, got " + std::to_string(value));
      }
      *it->i = static_cast<int>(value);
    }
  }
  return t;
}

GeneratorConfig load_generator_config(const std::filesystem::path& file) {
  GeneratorConfig c;
  const YAML::Node g = core::load_yaml_map(file, "generator", "generator config");
  auto fs = fields(c);
  for (const auto& kv : g) {
    const std::string key = kv.first.as<std::string>();
    if (key == "test_split") {
      if (!kv.second.IsMap()) throw std::runtime_error(file.string() + ": generator: test_split: must be a map of generator keys");
      for (const auto& t : kv.second) {
        const std::string name = t.first.as<std::string>();
        const auto f = std::find_if(fs.begin(), fs.end(), [&](const Field& x) { return name == x.name; });
        if (f == fs.end()) throw std::runtime_error(file.string() + ": generator: test_split: unknown key '" + name + "'");
        try {
          c.test_split_overrides[name] = f->d != nullptr ? t.second.as<double>() : static_cast<double>(t.second.as<int>());
        } catch (const YAML::Exception& e) {
          throw std::runtime_error(file.string() + ": generator: test_split: key '" + name + "': " + e.what());
        }
        if (!std::isfinite(c.test_split_overrides[name])) {
          throw std::runtime_error(file.string() + ": generator: test_split: key '" + name + "' is not a finite number");
        }
      }
      continue;
    }
    const auto it = std::find_if(fs.begin(), fs.end(), [&](const Field& f) { return key == f.name; });
    if (it == fs.end()) throw std::runtime_error(file.string() + ": generator: unknown key '" + key + "'");
    try {
      if (it->d != nullptr) *it->d = kv.second.as<double>();
      else *it->i = kv.second.as<int>();
    } catch (const YAML::Exception& e) {
      throw std::runtime_error(file.string() + ": generator: key '" + key + "': " + e.what());
    }
  }
  check_ranges(c, file.string());
  if (!c.test_split_overrides.empty()) check_ranges(test_split_config(c), file.string() + " (test_split)");
  return c;
}

std::string generated_benchmark_id(ScenarioKind kind, int index) {
  std::string k;
  switch (kind) {
    case ScenarioKind::highway: k = "Highway"; break;
    case ScenarioKind::merge: k = "Merge"; break;
    case ScenarioKind::intersection: k = "Intersection"; break;
    case ScenarioKind::tjunction: k = "TJunction"; break;
  }
  return "ZAM_UAP" + k + "-" + std::to_string(index) + "_1_T-1";
}

GeneratedScenario generate_scenario(ScenarioKind kind, std::uint64_t seed, const std::string& benchmark_id,
                                    const GeneratorConfig& c) {
  std::string last_reason = "no attempt";
  const bool junction = kind == ScenarioKind::intersection || kind == ScenarioKind::tjunction;
  const int goal_step_max = junction ? c.junction_goal_step_max : c.goal_step_max;
  const int max_steps = goal_step_max + c.goal_window_after_steps + c.recorded_extra_steps + 1;
  for (int attempt = 0; attempt < c.max_attempts; ++attempt) {
    Rng rng(gen::mix_seed(seed, static_cast<std::uint64_t>(attempt)));
    gen::Road road = kind == ScenarioKind::highway   ? gen::build_highway(c, rng)
                     : kind == ScenarioKind::merge   ? gen::build_merge(c, rng)
                                                     : gen::build_junction(c, rng, kind == ScenarioKind::intersection);
    gen::Traffic tr = gen::simulate(road, kind, c, rng, max_steps);
    if (tr.witness < 0) {
      last_reason = "no place for the witness";
      continue;
    }
    const Track& w = tr.tracks[static_cast<std::size_t>(tr.witness)];
    const int hi = std::min(goal_step_max, w.last_step() - 5);
    if (hi < c.goal_step_min) {
      last_reason = "the witness leaves the map too early";
      continue;
    }
    int lo = c.goal_step_min;
    if (road.is_junction) {
      // The goal lies on the exit arm, after the witness crossed the junction box, so reaching it
      // means crossing (not stopping at the stop line).
      // Inside the box's circumcircle, then out of it by half a car: true for every turn (a right
      // turn never comes closer to the centre than the box's half side).
      const double inside = road.junction.half_size * std::numbers::sqrt2;
      const double outside = inside + 0.5 * w.length;
      int entered = -1, exited = -1;
      for (int k = w.spawn_step; k <= w.last_step() && exited < 0; ++k) {
        const double d = (w.pos[static_cast<std::size_t>(k - w.spawn_step)] - road.junction.centre).norm();
        if (entered < 0 && d < inside) entered = k;
        if (entered >= 0 && d > outside) exited = k;
      }
      if (exited < 0 || exited + 3 > hi) {
        if (std::getenv("UAP_GEN_DEBUG") != nullptr) {
          std::fprintf(stderr, "attempt %d: witness entered %d exited %d hi %d last %d\n", attempt, entered, exited, hi, w.last_step());
        }
        last_reason = "the witness does not cross the junction in time";
        continue;
      }
      lo = std::max(lo, exited + 3);
    }
    const int kg = rng.integer(lo, hi);
    const int steps = std::min(max_steps, kg + c.goal_window_after_steps + c.recorded_extra_steps + 1);
    // Drop what lies past the recording.
    for (Track& t : tr.tracks) {
      const int keep = std::max(0, std::min(static_cast<int>(t.pos.size()), steps - t.spawn_step));
      t.pos.resize(static_cast<std::size_t>(keep));
      t.v.resize(static_cast<std::size_t>(keep));
      t.a.resize(static_cast<std::size_t>(keep));
      t.path_heading.resize(static_cast<std::size_t>(keep));
      t.yaw.resize(static_cast<std::size_t>(keep));
    }
    const std::string why = validate(road, tr, steps);
    if (!why.empty()) {
      if (std::getenv("UAP_GEN_DEBUG") != nullptr) std::fprintf(stderr, "attempt %d: %s\n", attempt, why.c_str());
      last_reason = why;
      continue;
    }

    GeneratedScenario out;
    out.kind = kind;
    out.seed = seed;
    out.attempts = attempt + 1;
    scenario::Scenario& sc = out.scenario;
    sc.benchmark_id = benchmark_id;
    sc.version = "2020a";
    sc.dt = 0.1;
    sc.author = "UAP scenario generator";
    sc.affiliation = "UAP";
    sc.source = "uap generate: " + std::string(to_string(kind)) + ", seed " + std::to_string(seed);
    sc.date = "2025-01-01";
    sc.tags = tags_of(kind);
    sc.lanelets = road.lanelets;
    for (auto& [id, l] : sc.lanelets) {
      for (auto* b : {&l.left_bound, &l.right_bound}) {
        for (auto& p : *b) p = Vec2(round_to(p.x(), 1e-3), round_to(p.y(), 1e-3));
      }
    }
    const auto near_witness = [&](const Track& t) {
      if (c.keep_radius_m <= 0.0) return true;
      const double r2 = c.keep_radius_m * c.keep_radius_m;
      for (std::size_t i = 0; i < t.pos.size(); ++i) {
        const int k = t.spawn_step + static_cast<int>(i);
        if (!w.alive_at(k)) continue;
        if ((t.pos[i] - w.pos[static_cast<std::size_t>(k - w.spawn_step)]).squaredNorm() <= r2) return true;
      }
      return false;
    };
    for (const Track& t : tr.tracks) {
      if (t.witness || t.pos.size() < 2 || !near_witness(t)) continue;
      scenario::Obstacle o;
      o.id = t.id;
      o.role = scenario::ObstacleRole::dynamic_obstacle;
      o.type = t.type;
      o.shape = scenario::Rectangle{round_to(t.length, 1e-3), round_to(t.width, 1e-3), 0.0, Vec2::Zero()};
      o.initial_state = obstacle_state(t, 0, t.spawn_step);
      for (std::size_t i = 1; i < t.pos.size(); ++i) o.trajectory.push_back(obstacle_state(t, i, t.spawn_step + static_cast<int>(i)));
      sc.obstacles.push_back(std::move(o));
      for (const auto& r : t.rare) {
        if (r.step < steps) out.rare.push_back(r);
      }
      for (const auto& r : t.conflicts) {
        if (r.step < steps) out.conflicts.push_back(r);
      }
    }
    scenario::PlanningProblem pp;
    pp.id = 9000;
    pp.initial_state = obstacle_state(w, 0, 0);
    pp.initial_state.acceleration = 0.0;
    pp.initial_state.yaw_rate = 0.0;
    pp.initial_state.slip_angle = 0.0;
    const auto gi = static_cast<std::size_t>(kg - w.spawn_step);
    scenario::GoalState goal;
    goal.time_step = {kg - c.goal_window_before_steps, kg + c.goal_window_after_steps};
    const double vg = w.v[gi];
    const double glen = std::clamp(c.goal_length_per_mps * vg, c.goal_length_min_m, c.goal_length_max_m);
    scenario::GoalPosition pos;
    pos.shapes.push_back(scenario::Rectangle{round_to(glen, 1e-3), round_to(c.lane_width_m, 1e-3),
                                             round_to(w.yaw[gi], 1e-4),
                                             Vec2(round_to(w.pos[gi].x(), 1e-3), round_to(w.pos[gi].y(), 1e-3))});
    goal.position = pos;
    if (rng.chance(c.goal_velocity_probability)) {
      goal.velocity = scenario::RealInterval{round_to(std::max(0.0, vg - c.goal_velocity_halfwidth_mps), 1e-3),
                                             round_to(vg + c.goal_velocity_halfwidth_mps, 1e-3)};
    }
    pp.goals.push_back(goal);
    sc.planning_problems.push_back(pp);

    // The witness trajectory as the solution (until the end of the recording).
    Solution& sol = out.solution;
    sol.benchmark_id = benchmark_id;
    sol.planning_problem_id = pp.id;
    sol.vehicle_type = 2;
    sol.first_step = 0;
    const std::size_t n = w.pos.size();
    for (std::size_t i = 0; i < n; ++i) {
      core::State s;
      s.t_s = static_cast<double>(i) * 0.1;
      s.x = w.pos[i].x();
      s.y = w.pos[i].y();
      s.yaw = w.yaw[i];
      s.v = w.v[i];
      s.a = i + 1 < n ? (w.v[i + 1] - w.v[i]) / 0.1 : 0.0;
      if (i > 0 && i + 1 < n) {
        const double ds = (w.pos[i + 1] - w.pos[i - 1]).norm();
        s.curvature = ds > 0.05 ? core::wrap_angle(w.yaw[i + 1] - w.yaw[i - 1]) / ds : 0.0;
      }
      sol.trajectory.states.push_back(s);
    }
    return out;
  }
  throw std::runtime_error("generate " + benchmark_id + " (" + std::string(to_string(kind)) + ", seed " +
                           std::to_string(seed) + "): no valid traffic in " + std::to_string(c.max_attempts) +
                           " attempts; last: " + last_reason);
}

std::vector<std::string> dataset_splits(int n, std::uint64_t seed) {
  std::vector<int> perm(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) perm[static_cast<std::size_t>(i)] = i;
  Rng rng(gen::mix_seed(seed, 0x5EED5EEDULL));
  for (int i = n - 1; i > 0; --i) std::swap(perm[static_cast<std::size_t>(i)], perm[static_cast<std::size_t>(rng.integer(0, i))]);
  const int n_train = static_cast<int>(std::lround(0.6 * n));
  const int n_val = static_cast<int>(std::lround(0.2 * n));
  std::vector<std::string> split(static_cast<std::size_t>(n));
  for (int r = 0; r < n; ++r) {
    split[static_cast<std::size_t>(perm[static_cast<std::size_t>(r)])] = r < n_train ? "train" : (r < n_train + n_val ? "validation" : "test");
  }
  return split;
}

std::vector<DatasetEntry> generate_dataset(const DatasetRequest& req, std::ostream* progress) {
  if (req.count < 1) throw std::invalid_argument("generate: --count must be >= 1");
  const std::vector<ScenarioKind> kinds = req.kinds.empty() ? parse_kinds("") : req.kinds;
  std::filesystem::create_directories(req.out);
  const auto splits = dataset_splits(req.count, req.seed);
  const GeneratorConfig test_config = test_split_config(req.config);  // the epistemic shift, if any
  core::ProgressBar bar(progress, req.count, "generate");
  const auto lines = core::parallel_map(
      req.count, req.jobs,
      [&](int i) {
        const ScenarioKind kind = kinds[static_cast<std::size_t>(i) % kinds.size()];
        const int index = i / static_cast<int>(kinds.size()) + 1;
        const std::uint64_t seed = gen::mix_seed(req.seed, static_cast<std::uint64_t>(i));
        const std::string id = generated_benchmark_id(kind, index);
        const bool shifted = splits[static_cast<std::size_t>(i)] == "test" && !req.config.test_split_overrides.empty();
        const GeneratedScenario g = generate_scenario(kind, seed, id, shifted ? test_config : req.config);
        const auto file = req.out / (id + ".xml");
        scenario::write_scenario(g.scenario, file);
        write_solution(g.solution, solution_path_for(file));
        std::string rare;
        const auto events = [](const std::vector<RareEvent>& list) {
          std::string text;
          for (const auto& r : list) text += (text.empty() ? "" : ";") + std::to_string(r.obstacle_id) + ":" + r.behaviour + ":" + std::to_string(r.step);
          return text;
        };
        return id + ".xml," + std::string(to_string(kind)) + "," + std::to_string(seed) + "," + std::to_string(g.attempts) + "," +
               events(g.rare) + "," + events(g.conflicts);
      },
      [&](int done) { bar.update(done); });
  bar.finish();
  std::vector<DatasetEntry> entries;
  std::ostringstream manifest;
  manifest << "file,kind,seed,split,attempts,rare_behaviours,conflicts\n";
  nlohmann::json split = {{"seed", req.seed}, {"ratio", "3:1:1"}, {"train", nlohmann::json::array()},
                          {"validation", nlohmann::json::array()}, {"test", nlohmann::json::array()},
                          {"with_rare_behaviours", nlohmann::json::array()}};
  if (!req.config.test_split_overrides.empty()) split["test_split_overrides"] = req.config.test_split_overrides;
  for (int i = 0; i < req.count; ++i) {
    std::vector<std::string> f;
    std::stringstream ss(lines[static_cast<std::size_t>(i)]);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    while (f.size() < 6) f.emplace_back();
    DatasetEntry e;
    e.file = f[0];
    e.kind = parse_kind(f[1]);
    e.seed = std::stoull(f[2]);
    e.attempts = std::stoi(f[3]);
    e.split = splits[static_cast<std::size_t>(i)];
    std::stringstream rs(f[4]);
    for (std::string r; std::getline(rs, r, ';');) {
      const auto a = r.find(':'), b = r.rfind(':');
      if (a == std::string::npos || b == a) continue;
      e.rare.push_back({std::stoi(r.substr(0, a)), r.substr(a + 1, b - a - 1), std::stoi(r.substr(b + 1))});
    }
    manifest << e.file << ',' << f[1] << ',' << e.seed << ',' << e.split << ',' << e.attempts << ',' << f[4] << ',' << f[5] << "\n";
    split[e.split].push_back(e.file);
    if (!e.rare.empty()) split["with_rare_behaviours"].push_back(e.file);
    entries.push_back(std::move(e));
  }
  core::write_file_atomically(req.out / "manifest.csv", manifest.str());
  core::write_file_atomically(req.out / "split.json", split.dump(2) + "\n");
  return entries;
}

}  // namespace uap::generator
