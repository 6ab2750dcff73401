// RefinerConfig from YAML: known keys only, every value checked.
#include "uap_refiner/config.hpp"

#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>

namespace uap::refiner {

namespace {

template <typename T>
T read(const YAML::Node& v, const std::string& key) {
  try {
    return v.as<T>();
  } catch (const YAML::Exception&) {
    throw std::invalid_argument("refiner config: bad value for '" + key + "'");
  }
}

double finite(const YAML::Node& v, const std::string& key) {
  const auto d = read<double>(v, key);
  if (!std::isfinite(d)) throw std::invalid_argument("refiner config: '" + key + "' is not finite");
  return d;
}

double non_negative(const YAML::Node& v, const std::string& key) {
  const double d = finite(v, key);
  if (d < 0.0) throw std::invalid_argument("refiner config: '" + key + "' must be >= 0");
  return d;
}

using Setters = std::map<std::string, std::function<void(const YAML::Node&, const std::string&)>>;

void apply(const YAML::Node& node, const Setters& setters, const std::string& prefix) {
  if (!node.IsMap()) throw std::invalid_argument("refiner config: '" + prefix + "' must be a map");
  for (const auto& kv : node) {
    const auto key = kv.first.as<std::string>();
    const auto it = setters.find(key);
    if (it == setters.end()) throw std::invalid_argument("refiner config: unknown key '" + prefix + key + "'");
    it->second(kv.second, prefix + key);
  }
}

}  // namespace

RefinerConfig refiner_config_from_yaml(const YAML::Node& node) {
  RefinerConfig c;
  if (!node || node.IsNull()) return c;
  RefinerWeights& w = c.weights;
  RiskTermConfig& r = c.risk;
  const Setters weights = {
      {"speed", [&](const YAML::Node& v, const std::string& k) { w.speed = non_negative(v, k); }},
      {"heading", [&](const YAML::Node& v, const std::string& k) { w.heading = non_negative(v, k); }},
      {"mean_speed", [&](const YAML::Node& v, const std::string& k) { w.mean_speed = non_negative(v, k); }},
      {"lateral", [&](const YAML::Node& v, const std::string& k) { w.lateral = non_negative(v, k); }},
      {"jerk", [&](const YAML::Node& v, const std::string& k) { w.jerk = non_negative(v, k); }},
      {"steering_rate", [&](const YAML::Node& v, const std::string& k) { w.steering_rate = non_negative(v, k); }},
      {"steering_rate_abs",
       [&](const YAML::Node& v, const std::string& k) { w.steering_rate_abs = non_negative(v, k); }},
      {"steering_rate_abs_eps",
       [&](const YAML::Node& v, const std::string& k) {
         w.steering_rate_abs_eps = non_negative(v, k);
         if (!(w.steering_rate_abs_eps > 0.0)) throw std::invalid_argument("refiner config: '" + k + "' must be > 0");
       }},
      {"acceleration", [&](const YAML::Node& v, const std::string& k) { w.acceleration = non_negative(v, k); }},
      {"curvature", [&](const YAML::Node& v, const std::string& k) { w.curvature = non_negative(v, k); }},
      {"risk", [&](const YAML::Node& v, const std::string& k) { w.risk = non_negative(v, k); }},
  };
  const Setters risk = {
      {"enabled", [&](const YAML::Node& v, const std::string& k) { r.enabled = read<bool>(v, k); }},
      {"inflation_m", [&](const YAML::Node& v, const std::string& k) { r.inflation_m = non_negative(v, k); }},
      {"harm_c", [&](const YAML::Node& v, const std::string& k) { r.harm_c = finite(v, k); }},
      {"harm_k", [&](const YAML::Node& v, const std::string& k) { r.harm_k = finite(v, k); }},
      {"harm_min", [&](const YAML::Node& v, const std::string& k) { r.harm_min = non_negative(v, k); }},
      {"cutoff_m", [&](const YAML::Node& v, const std::string& k) { r.cutoff_m = non_negative(v, k); }},
  };
  ComparisonConfig& cmp = c.comparison;
  const Setters comparison = {
      {"k_jerk", [&](const YAML::Node& v, const std::string& k) { cmp.k_jerk = non_negative(v, k); }},
      {"k_steering_rate", [&](const YAML::Node& v, const std::string& k) { cmp.k_steering_rate = non_negative(v, k); }},
  };
  const Setters top = {
      {"horizon_steps",
       [&](const YAML::Node& v, const std::string& k) {
         c.horizon_steps = read<int>(v, k);
         if (c.horizon_steps < 1) throw std::invalid_argument("refiner config: '" + k + "' must be >= 1");
       }},
      {"dt_s",
       [&](const YAML::Node& v, const std::string& k) {
         c.dt_s = finite(v, k);
         if (c.dt_s <= 0.0) throw std::invalid_argument("refiner config: '" + k + "' must be > 0");
       }},
      {"corridor_half_width_m",
       [&](const YAML::Node& v, const std::string& k) { c.corridor_half_width_m = non_negative(v, k); }},
      {"corridor_include_warm_start",
       [&](const YAML::Node& v, const std::string& k) { c.corridor_include_warm_start = read<bool>(v, k); }},
      {"corridor_from_drivable_area",
       [&](const YAML::Node& v, const std::string& k) { c.corridor_from_drivable_area = read<bool>(v, k); }},
      {"corridor_probe_step_m",
       [&](const YAML::Node& v, const std::string& k) {
         c.corridor_probe_step_m = finite(v, k);
         if (c.corridor_probe_step_m <= 0.0) throw std::invalid_argument("refiner config: '" + k + "' must be > 0");
       }},
      {"corridor_margin_m", [&](const YAML::Node& v, const std::string& k) { c.corridor_margin_m = non_negative(v, k); }},
      {"max_lateral_acceleration_mps2",
       [&](const YAML::Node& v, const std::string& k) { c.max_lateral_acceleration_mps2 = finite(v, k); }},
      {"max_speed_mps", [&](const YAML::Node& v, const std::string& k) { c.max_speed_mps = non_negative(v, k); }},
      {"ipopt_options_file",
       [&](const YAML::Node& v, const std::string& k) { c.ipopt_options_file = read<std::string>(v, k); }},
      {"max_iter",
       [&](const YAML::Node& v, const std::string& k) {
         c.max_iter = read<int>(v, k);
         if (c.max_iter < 0) throw std::invalid_argument("refiner config: '" + k + "' must be >= 0");
       }},
      {"max_cpu_time_s", [&](const YAML::Node& v, const std::string& k) { c.max_cpu_time_s = non_negative(v, k); }},
      {"warm_start_previous", [&](const YAML::Node& v, const std::string& k) { c.warm_start_previous = read<bool>(v, k); }},
      {"warm_start_mu_init",
       [&](const YAML::Node& v, const std::string& k) {
         c.warm_start_mu_init = non_negative(v, k);
         if (!(c.warm_start_mu_init > 0.0)) throw std::invalid_argument("refiner config: '" + k + "' must be > 0");
       }},
      {"weights", [&](const YAML::Node& v, const std::string&) { apply(v, weights, "weights."); }},
      {"risk", [&](const YAML::Node& v, const std::string&) { apply(v, risk, "risk."); }},
      {"comparison", [&](const YAML::Node& v, const std::string&) { apply(v, comparison, "comparison."); }},
  };
  apply(node, top, "");
  return c;
}

RefinerConfig load_refiner_config(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
  try {
    return refiner_config_from_yaml(root["refiner"] ? root["refiner"] : root);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

}  // namespace uap::refiner
