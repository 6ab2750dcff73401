// Perception limits: range, line-of-sight occlusion, Gaussian position noise, observed histories.
#include "uap_sim/perception.hpp"

#include "uap_core/yaml_file.hpp"
#include "uap_sim/config_paths.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace uap::sim {
namespace {

PerceptionConfig parse_preset(const YAML::Node& n, const std::string& name, const std::string& where) {
  PerceptionConfig c;
  c.name = name;
  if (!n.IsMap()) throw std::runtime_error(where + ": preset '" + name + "' is not a map");
  for (const auto& kv : n) {
    const std::string key = kv.first.as<std::string>();
    try {
      if (key == "sensor_range_m") c.sensor_range_m = kv.second.as<double>();
      else if (key == "occlusion") c.occlusion = kv.second.as<bool>();
      else if (key == "min_visible_corners") c.min_visible_corners = kv.second.as<int>();
      else if (key == "noise_sigma_m") c.noise_sigma_m = kv.second.as<double>();
      else if (key == "seed") c.seed = kv.second.as<std::uint64_t>();
      else if (key == "history_steps") c.history_steps = kv.second.as<int>();
      else throw std::runtime_error("unknown key '" + key + "'");
    } catch (const YAML::Exception& e) {
      throw std::runtime_error(where + ": preset '" + name + "': key '" + key + "': " + e.what());
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(where + ": preset '" + name + "': " + e.what());
    }
  }
  if (c.sensor_range_m < 0 || c.noise_sigma_m < 0 || c.min_visible_corners < 1 || c.min_visible_corners > 4 ||
      c.history_steps < 1) {
    throw std::runtime_error(where + ": preset '" + name +
                             "': sensor_range_m and noise_sigma_m must be >= 0, min_visible_corners in 1..4, "
                             "history_steps >= 1");
  }
  return c;
}

YAML::Node load_presets(const std::filesystem::path& file) {
  return core::load_yaml_map(file, "presets", "perception presets");
}

}  // namespace

PerceptionConfig load_perception_preset(const std::filesystem::path& file, const std::string& name) {
  const YAML::Node presets = load_presets(file);
  const YAML::Node n = presets[name];
  if (!n) {
    std::string known;
    for (const auto& kv : presets) known += (known.empty() ? "" : ", ") + kv.first.as<std::string>();
    throw std::runtime_error(file.string() + ": unknown perception preset '" + name + "' (known: " + known + ")");
  }
  return parse_preset(n, name, file.string());
}

PerceptionConfig perception_preset(const std::string& name) {
  return load_perception_preset(default_config_path("perception.yaml"), name);
}

std::vector<std::string> perception_preset_names(const std::filesystem::path& file) {
  std::vector<std::string> out;
  for (const auto& kv : load_presets(file)) out.push_back(kv.first.as<std::string>());
  return out;
}

bool segment_blocked_by_box(const core::Vec2& a, const core::Vec2& b, const core::OrientedBox& box) {
  // Liang-Barsky clipping in the box frame; a box shrunk by 1 mm so grazing rays are not blocked.
  const double c = std::cos(box.yaw), s = std::sin(box.yaw);
  const core::Vec2 da = a - box.center, db = b - box.center;
  const double ax = c * da.x() + s * da.y(), ay = -s * da.x() + c * da.y();
  const double bx = c * db.x() + s * db.y(), by = -s * db.x() + c * db.y();
  const double hx = 0.5 * box.length - 1e-3, hy = 0.5 * box.width - 1e-3;
  if (hx <= 0 || hy <= 0) return false;
  double t0 = 0.0, t1 = 1.0;
  const double dx = bx - ax, dy = by - ay;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {ax + hx, hx - ax, ay + hy, hy - ay};
  for (int i = 0; i < 4; ++i) {
    if (std::abs(p[i]) < 1e-15) {
      if (q[i] < 0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
    if (t0 > t1) return false;
  }
  return t1 - t0 > 1e-9;
}

Perception::Perception(PerceptionConfig config) : config_(std::move(config)), rng_(config_.seed) {}

std::vector<std::size_t> Perception::visible(const core::State& ego, const std::vector<WorldObstacle>& world) const {
  std::vector<std::size_t> out;
  const core::Vec2 eye(ego.x, ego.y);
  const double r2 = config_.sensor_range_m * config_.sensor_range_m;
  std::vector<core::OrientedBox> boxes;
  std::vector<double> radius;
  if (config_.occlusion) {
    boxes.reserve(world.size());
    radius.reserve(world.size());
    for (const auto& w : world) {
      boxes.push_back(core::footprint(w.state, w.length_m, w.width_m));
      radius.push_back(0.5 * std::hypot(w.length_m, w.width_m));
    }
  }
  for (std::size_t i = 0; i < world.size(); ++i) {
    const core::Vec2 c(world[i].state.x, world[i].state.y);
    if (config_.sensor_range_m > 0 && (c - eye).squaredNorm() > r2) continue;
    if (!config_.occlusion) {
      out.push_back(i);
      continue;
    }
    const auto corners = boxes[i].corners();
    int seen = 0;
    for (int k = 0; k < 4 && seen < config_.min_visible_corners; ++k) {
      const core::Vec2& tgt = corners[static_cast<std::size_t>(k)];
      const core::Vec2 seg = tgt - eye;
      const double len2 = seg.squaredNorm();
      bool blocked = false;
      for (std::size_t j = 0; j < world.size() && !blocked; ++j) {
        if (j == i) continue;
        // Cheap reject: distance from the occluder's centre to the segment vs its bounding radius.
        const core::Vec2 oc = boxes[j].center - eye;
        const double t = len2 > 0 ? std::clamp(oc.dot(seg) / len2, 0.0, 1.0) : 0.0;
        if ((oc - t * seg).squaredNorm() > radius[j] * radius[j]) continue;
        blocked = segment_blocked_by_box(eye, tgt, boxes[j]);
      }
      if (!blocked) ++seen;
    }
    if (seen >= config_.min_visible_corners) out.push_back(i);
  }
  return out;
}

std::vector<core::ObservedObstacle> Perception::observe(int step, const core::State& ego,
                                                        const std::vector<WorldObstacle>& world) {
  const std::vector<std::size_t> vis = visible(ego, world);
  std::vector<char> seen(world.size(), 0);
  for (const std::size_t i : vis) seen[i] = 1;
  const auto hist = static_cast<std::size_t>(config_.history_steps);
  std::vector<core::ObservedObstacle> out;
  out.reserve(vis.size());
  for (std::size_t i = 0; i < world.size(); ++i) {
    const WorldObstacle& w = world[i];
    auto it = tracks_.find(w.id);
    if (!seen[i] && it == tracks_.end()) continue;  // never seen: no track yet
    if (it == tracks_.end()) {
      Track t;
      t.type = w.type;
      t.length_m = w.length_m;
      t.width_m = w.width_m;
      it = tracks_.emplace(w.id, std::move(t)).first;
    }
    core::ObservedSample sample;
    sample.step = step;
    sample.observed = seen[i] != 0;
    if (sample.observed) {
      sample.state = w.state;
      if (config_.noise_sigma_m > 0) {
        sample.state.x += config_.noise_sigma_m * normal_(rng_);
        sample.state.y += config_.noise_sigma_m * normal_(rng_);
      }
    }
    auto& h = it->second.history;
    h.push_back(sample);
    if (h.size() > hist) h.erase(h.begin(), h.begin() + static_cast<std::ptrdiff_t>(h.size() - hist));
    if (sample.observed) {
      core::ObservedObstacle o;
      o.id = w.id;
      o.type = it->second.type;
      o.length_m = it->second.length_m;
      o.width_m = it->second.width_m;
      o.history = h;
      out.push_back(std::move(o));
    }
  }
  return out;
}

}  // namespace uap::sim
