// YAML loading, validation and writing of SamplingPlannerConfig. One field table (visit_fields)
// serves the parser, the writer and the error messages, so a key cannot be half-added.
#include "uap_sampling_planner/config.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace uap::planning {

namespace {

/// Calls f(section, key, field) for every configurable field.
template <class Config, class F>
void visit_fields(Config& c, F&& f) {
  f("sampling", "horizon_s", c.sampling.horizon_s);
  f("sampling", "dt_s", c.sampling.dt_s);
  f("sampling", "lateral_offsets", c.sampling.lateral_offsets);
  f("sampling", "lateral_min_m", c.sampling.lateral_min_m);
  f("sampling", "lateral_max_m", c.sampling.lateral_max_m);
  f("sampling", "velocity_samples", c.sampling.velocity_samples);
  f("sampling", "include_current_speed", c.sampling.include_current_speed);
  f("sampling", "velocity_range_accel_mps2", c.sampling.velocity_range_accel_mps2);
  f("sampling", "low_speed_threshold_mps", c.sampling.low_speed_threshold_mps);
  f("sampling", "short_velocity_samples", c.sampling.short_velocity_samples);
  f("sampling", "short_end_time_s", c.sampling.short_end_time_s);
  f("sampling", "position_targets", c.sampling.position_targets);
  f("sampling", "goal_lateral_target", c.sampling.goal_lateral_target);
  f("sampling", "goal_heading_target", c.sampling.goal_heading_target);
  f("sampling", "short_lateral_offsets", c.sampling.short_lateral_offsets);
  f("sampling", "short_lateral_time_s", c.sampling.short_lateral_time_s);
  f("emergency", "enabled", c.emergency.enabled);
  f("emergency", "lateral_targets", c.emergency.lateral_targets);
  f("emergency", "lateral_step_m", c.emergency.lateral_step_m);
  f("emergency", "deceleration_mps2", c.emergency.deceleration_mps2);
  f("feasibility", "max_speed_mps", c.feasibility.max_speed_mps);
  f("feasibility", "max_lateral_acceleration_mps2", c.feasibility.max_lateral_acceleration_mps2);
  f("feasibility", "max_yaw_rate_radps", c.feasibility.max_yaw_rate_radps);
  f("feasibility", "acceleration_tolerance_mps2", c.feasibility.acceleration_tolerance_mps2);
  f("feasibility", "curvature_tolerance_pm", c.feasibility.curvature_tolerance_pm);
  f("feasibility", "yaw_rate_tolerance_radps", c.feasibility.yaw_rate_tolerance_radps);
  f("feasibility", "speed_tolerance_mps", c.feasibility.speed_tolerance_mps);
  f("checks", "road_boundary", c.checks.road_boundary);
  f("checks", "boundary_group_steps", c.checks.boundary_group_steps);
  f("checks", "preliminary_collision", c.checks.preliminary_collision);
  f("cost", "k_risk", c.cost.k_risk);
  f("cost", "k_boundary", c.cost.k_boundary);
  f("cost", "k_target", c.cost.k_target);
  f("cost", "k_global_path", c.cost.k_global_path);
  f("cost", "k_goal", c.cost.k_goal);
  f("cost", "boundary_harm_c", c.cost.boundary_harm_c);
  f("cost", "boundary_harm_k", c.cost.boundary_harm_k);
  f("cost", "preferred_speed_mps", c.cost.preferred_speed_mps);
  f("cost", "goal_braking_mps2", c.cost.goal_braking_mps2);
  f("cost", "goal_position_margin_m", c.cost.goal_position_margin_m);
  f("cost", "goal_velocity_lookahead_s", c.cost.goal_velocity_lookahead_s);
  f("cost", "desired_speed", c.cost.desired_speed);
  f("cost", "goal_lateral_lead_m", c.cost.goal_lateral_lead_m);
  f("cost", "goal_lateral_lead_s", c.cost.goal_lateral_lead_s);
  f("cost", "goal_lateral_margin_m", c.cost.goal_lateral_margin_m);
  f("cost", "no_goal_speed_mps", c.cost.no_goal_speed_mps);
  f("selection", "min_passing_tier", c.selection.min_passing_tier);
  f("selection", "emergency_in_primary", c.selection.emergency_in_primary);
  f("selection", "fallback_by_risk", c.selection.fallback_by_risk);
  f("selection", "lazy_risk", c.selection.lazy_risk);
  f("output", "candidates", c.output.candidates);
}

DesiredSpeedModel desired_speed_from_string(const std::string& s, const std::string& where) {
  if (s == "window_middle") return DesiredSpeedModel::window_middle;
  if (s == "arrive_in_window") return DesiredSpeedModel::arrive_in_window;
  throw std::invalid_argument(where + ": '" + s + "' is not one of window_middle, arrive_in_window");
}

core::CandidateTier tier_from_string(const std::string& s, const std::string& where) {
  for (auto t : {core::CandidateTier::valid, core::CandidateTier::collision_check_failed, core::CandidateTier::off_road}) {
    if (s == core::to_string(t)) return t;
  }
  throw std::invalid_argument(where + ": '" + s + "' is not one of valid, collision_check_failed, off_road");
}

struct Reader {
  const YAML::Node& sections;
  std::string source;
  std::set<std::string>* seen;
  template <class T>
  void operator()(const char* section, const char* key, T& field) const {
    const YAML::Node sec = sections[section];
    if (!sec) return;
    const YAML::Node value = sec[key];
    if (!value) return;
    const std::string where = source + ": " + section + "." + key;
    seen->insert(std::string(section) + "." + key);
    if (!value.IsScalar()) throw std::invalid_argument(where + ": expected a scalar");
    try {
      if constexpr (std::is_same_v<T, core::CandidateTier>) {
        field = tier_from_string(value.as<std::string>(), where);
      } else if constexpr (std::is_same_v<T, DesiredSpeedModel>) {
        field = desired_speed_from_string(value.as<std::string>(), where);
      } else {
        field = value.as<T>();
      }
    } catch (const YAML::Exception&) {
      throw std::invalid_argument(where + ": cannot read '" + value.Scalar() + "' as " +
                                  (std::is_same_v<T, bool> ? "a boolean" : std::is_same_v<T, int> ? "an integer"
                                                                         : std::is_same_v<T, double> ? "a number"
                                                                                                     : "a tier"));
    }
  }
};

}  // namespace

int SamplingPlannerConfig::horizon_steps() const {
  return static_cast<int>(std::lround(sampling.horizon_s / sampling.dt_s));
}
int SamplingPlannerConfig::lateral_count() const {
  return sampling.lateral_offsets + (sampling.goal_lateral_target ? 1 : 0) + (sampling.goal_heading_target ? 1 : 0) +
         sampling.short_lateral_offsets;
}
int SamplingPlannerConfig::longitudinal_count() const {
  return sampling.velocity_samples + (sampling.include_current_speed ? 1 : 0) + sampling.short_velocity_samples +
         sampling.position_targets;
}
int SamplingPlannerConfig::primary_count() const { return lateral_count() * longitudinal_count(); }

SamplingPlannerConfig sampling_planner_preset(std::string_view name) {
  SamplingPlannerConfig c;
  if (name == "paper") return c;
  if (name == "goal_directed") {
    c.sampling.velocity_samples = 10;
    c.sampling.short_velocity_samples = 4;
    c.sampling.position_targets = 3;
    c.sampling.goal_lateral_target = true;
    c.sampling.goal_heading_target = true;
    c.sampling.short_lateral_offsets = 4;
    c.cost.desired_speed = DesiredSpeedModel::arrive_in_window;
    return c;
  }
  throw std::invalid_argument("sampling planner preset '" + std::string(name) + "': expected paper or goal_directed");
}
int SamplingPlannerConfig::emergency_count() const { return emergency.enabled ? 2 * emergency.lateral_targets : 0; }

void SamplingPlannerConfig::validate() const {
  const auto fail = [](const std::string& key, double v, const char* rule) {
    std::ostringstream os;
    os << "sampling planner config: " << key << " = " << v << " " << rule;
    throw std::invalid_argument(os.str());
  };
  const SamplingPlannerConfig& c = *this;
  visit_fields(c, [&](const char* section, const char* key, const auto& v) {
    if constexpr (std::is_same_v<std::decay_t<decltype(v)>, double>) {
      if (!std::isfinite(v)) fail(std::string(section) + "." + key, v, "must be finite");
    }
  });
  if (!(c.sampling.dt_s > 0.0)) fail("sampling.dt_s", c.sampling.dt_s, "must be > 0");
  if (!(c.sampling.horizon_s >= c.sampling.dt_s)) fail("sampling.horizon_s", c.sampling.horizon_s, "must be >= dt_s");
  if (std::abs(c.sampling.horizon_s / c.sampling.dt_s - horizon_steps()) > 1e-6)
    fail("sampling.horizon_s", c.sampling.horizon_s, "must be a whole number of dt_s steps");
  if (c.sampling.lateral_offsets < 1) fail("sampling.lateral_offsets", c.sampling.lateral_offsets, "must be >= 1");
  if (c.sampling.lateral_max_m < c.sampling.lateral_min_m)
    fail("sampling.lateral_max_m", c.sampling.lateral_max_m, "must be >= sampling.lateral_min_m");
  if (c.sampling.velocity_samples < (c.sampling.include_current_speed ? 0 : 1))
    fail("sampling.velocity_samples", c.sampling.velocity_samples, "must be >= 1 (>= 0 with include_current_speed)");
  if (c.sampling.velocity_range_accel_mps2 < 0.0)
    fail("sampling.velocity_range_accel_mps2", c.sampling.velocity_range_accel_mps2, "must be >= 0");
  if (c.sampling.low_speed_threshold_mps < 0.0)
    fail("sampling.low_speed_threshold_mps", c.sampling.low_speed_threshold_mps, "must be >= 0");
  if (c.emergency.lateral_targets < 1) fail("emergency.lateral_targets", c.emergency.lateral_targets, "must be >= 1");
  if (c.emergency.lateral_step_m < 0.0) fail("emergency.lateral_step_m", c.emergency.lateral_step_m, "must be >= 0");
  if (c.emergency.deceleration_mps2 < 0.0)
    fail("emergency.deceleration_mps2", c.emergency.deceleration_mps2, "must be >= 0");
  if (c.feasibility.max_speed_mps < 0.0) fail("feasibility.max_speed_mps", c.feasibility.max_speed_mps, "must be >= 0");
  for (const auto& [k, v] : {std::pair{"feasibility.acceleration_tolerance_mps2", c.feasibility.acceleration_tolerance_mps2},
                             std::pair{"feasibility.curvature_tolerance_pm", c.feasibility.curvature_tolerance_pm},
                             std::pair{"feasibility.yaw_rate_tolerance_radps", c.feasibility.yaw_rate_tolerance_radps},
                             std::pair{"feasibility.speed_tolerance_mps", c.feasibility.speed_tolerance_mps},
                             std::pair{"cost.k_risk", c.cost.k_risk}, std::pair{"cost.k_boundary", c.cost.k_boundary},
                             std::pair{"cost.k_target", c.cost.k_target},
                             std::pair{"cost.k_global_path", c.cost.k_global_path},
                             std::pair{"cost.k_goal", c.cost.k_goal},
                             std::pair{"cost.preferred_speed_mps", c.cost.preferred_speed_mps},
                             std::pair{"cost.goal_braking_mps2", c.cost.goal_braking_mps2},
                             std::pair{"cost.goal_position_margin_m", c.cost.goal_position_margin_m},
                             std::pair{"cost.goal_velocity_lookahead_s", c.cost.goal_velocity_lookahead_s},
                             std::pair{"cost.no_goal_speed_mps", c.cost.no_goal_speed_mps},
                             std::pair{"cost.goal_lateral_lead_m", c.cost.goal_lateral_lead_m},
                             std::pair{"cost.goal_lateral_lead_s", c.cost.goal_lateral_lead_s},
                             std::pair{"cost.goal_lateral_margin_m", c.cost.goal_lateral_margin_m}}) {
    if (v < 0.0) fail(k, v, "must be >= 0");
  }
  if (c.sampling.short_velocity_samples < 0)
    fail("sampling.short_velocity_samples", c.sampling.short_velocity_samples, "must be >= 0");
  if (c.sampling.short_lateral_offsets < 0)
    fail("sampling.short_lateral_offsets", c.sampling.short_lateral_offsets, "must be >= 0");
  if (!(c.sampling.short_lateral_time_s >= c.sampling.dt_s && c.sampling.short_lateral_time_s <= c.sampling.horizon_s))
    fail("sampling.short_lateral_time_s", c.sampling.short_lateral_time_s, "must be in [dt_s, horizon_s]");
  if (c.sampling.position_targets < 0) fail("sampling.position_targets", c.sampling.position_targets, "must be >= 0");
  if (!(c.sampling.short_end_time_s >= c.sampling.dt_s))
    fail("sampling.short_end_time_s", c.sampling.short_end_time_s, "must be >= dt_s");
  if (!(c.cost.goal_braking_mps2 > 0.0)) fail("cost.goal_braking_mps2", c.cost.goal_braking_mps2, "must be > 0");
  if (c.checks.boundary_group_steps < 1)
    fail("checks.boundary_group_steps", c.checks.boundary_group_steps, "must be >= 1");
  if (primary_count() + emergency_count() < 1) fail("sampling.lateral_offsets", c.sampling.lateral_offsets, "gives no candidate");
}

SamplingPlannerConfig sampling_planner_config_from_yaml(const YAML::Node& node_in, std::string_view source_in) {
  const std::string source(source_in);
  SamplingPlannerConfig c;
  if (!node_in || node_in.IsNull()) {
    c.validate();
    return c;
  }
  if (!node_in.IsMap()) throw std::invalid_argument(source + ": sampling planner config must be a map");
  const YAML::Node node = node_in["sampling_planner"] ? node_in["sampling_planner"] : node_in;
  if (node_in["sampling_planner"]) {
    // Beside the sampling_planner: section nothing is read; a key there (a `preset:` one level too
    // high) would be ignored silently.
    for (const auto& kv : node_in) {
      const std::string name = kv.first.as<std::string>();
      if (name != "sampling_planner") {
        throw std::invalid_argument(source + ": unknown top-level key '" + name +
                                    "' (the settings, preset included, go under sampling_planner:)");
      }
    }
  }
  if (!node.IsMap()) throw std::invalid_argument(source + ": sampling_planner must be a map");
  if (const YAML::Node preset = node["preset"]) {
    if (!preset.IsScalar()) throw std::invalid_argument(source + ": preset must be a name (paper or goal_directed)");
    try {
      c = sampling_planner_preset(preset.Scalar());
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(source + ": " + e.what());
    }
  }
  // Known sections and keys, from the field table.
  std::set<std::string> known_sections, known_keys;
  visit_fields(c, [&](const char* section, const char* key, const auto&) {
    known_sections.insert(section);
    known_keys.insert(std::string(section) + "." + key);
  });
  for (const auto& sec : node) {
    const std::string name = sec.first.as<std::string>();
    if (name == "preset") continue;
    if (known_sections.count(name) == 0) throw std::invalid_argument(source + ": unknown section '" + name + "'");
    if (sec.second.IsNull()) continue;
    if (!sec.second.IsMap()) throw std::invalid_argument(source + ": section '" + name + "' must be a map");
    for (const auto& kv : sec.second) {
      const std::string key = name + "." + kv.first.as<std::string>();
      if (known_keys.count(key) == 0) throw std::invalid_argument(source + ": unknown key '" + key + "'");
    }
  }
  std::set<std::string> seen;
  visit_fields(c, Reader{node, source, &seen});
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  return c;
}

SamplingPlannerConfig parse_sampling_planner_config(std::string_view yaml_text, std::string_view source) {
  YAML::Node node;
  try {
    node = YAML::Load(std::string(yaml_text));
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(std::string(source) + ": YAML syntax error: " + e.what());
  }
  return sampling_planner_config_from_yaml(node, source);
}

SamplingPlannerConfig load_sampling_planner_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("sampling planner config: cannot open '" + path + "'");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_sampling_planner_config(buffer.str(), path);
}

YAML::Node to_yaml(const SamplingPlannerConfig& config) {
  YAML::Node root;
  visit_fields(config, [&](const char* section, const char* key, const auto& v) {
    if constexpr (std::is_same_v<std::decay_t<decltype(v)>, core::CandidateTier>) {
      root[section][key] = std::string(core::to_string(v));
    } else if constexpr (std::is_same_v<std::decay_t<decltype(v)>, DesiredSpeedModel>) {
      root[section][key] = std::string(v == DesiredSpeedModel::window_middle ? "window_middle" : "arrive_in_window");
    } else {
      root[section][key] = v;
    }
  });
  return root;
}

SamplingPlannerConfig with_overrides(const SamplingPlannerConfig& config,
                                     const std::map<std::string, std::string>& overrides, std::string_view source) {
  YAML::Node root = to_yaml(config);
  for (const auto& [dotted, text] : overrides) {
    const auto dot = dotted.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == dotted.size()) {
      throw std::invalid_argument(std::string(source) + ": override key '" + dotted + "' must be section.key");
    }
    const std::string section = dotted.substr(0, dot), key = dotted.substr(dot + 1);
    if (!root[section] || !root[section][key]) {
      throw std::invalid_argument(std::string(source) + ": unknown key '" + dotted + "'");
    }
    root[section][key] = YAML::Load(text);
  }
  return sampling_planner_config_from_yaml(root, source);
}

}  // namespace uap::planning
