// YAML loading and validation of RiskParameters.
#include "uap_risk/parameters.hpp"

#include "uap_core/enum_names.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace uap::risk {

namespace {

constexpr core::EnumName<CheckVariant> kChecks[] = {
    {CheckVariant::none, "none"},
    {CheckVariant::sau, "sau"},
    {CheckVariant::lau, "lau"},
    {CheckVariant::ic, "ic"},
    {CheckVariant::mc, "mc"},
    {CheckVariant::layered, "layered"},
};

[[noreturn]] void fail(std::string_view source, const std::string& key, const std::string& what) {
  throw std::invalid_argument(std::string(source) + ": " + key + ": " + what);
}

void reject_unknown(const YAML::Node& node, const std::set<std::string>& known, std::string_view source,
                    const std::string& prefix) {
  for (const auto& kv : node) {
    const auto key = kv.first.as<std::string>();
    if (!known.count(key)) fail(source, prefix + key, "unknown key");
  }
}

double number(const YAML::Node& node, std::string_view source, const std::string& key) {
  try {
    const double v = node.as<double>();
    if (!std::isfinite(v)) fail(source, key, "not a finite number");
    return v;
  } catch (const YAML::Exception&) {
    fail(source, key, "not a number");
  }
}

std::string text(const YAML::Node& node, std::string_view source, const std::string& key) {
  try {
    return node.as<std::string>();
  } catch (const YAML::Exception&) {
    fail(source, key, "not a string");
  }
}

/// The value a string node names, by `parse` (one of the parse_* functions); `valid` lists the
/// names for the error message.
template <class Parse>
auto choice(const YAML::Node& node, std::string_view source, const std::string& key, Parse parse,
            std::string_view valid) {
  const auto s = text(node, source, key);
  const auto v = parse(s);
  if (!v) fail(source, key, "'" + s + "' is not " + std::string(valid));
  return *v;
}

}  // namespace

std::string_view to_string(CheckVariant v) { return core::enum_name(kChecks, v, "unknown"); }

std::optional<CheckVariant> parse_check_variant(std::string_view s) { return core::enum_from_name(kChecks, s); }

void RiskParameters::validate() const {
  const auto bad = [](const std::string& key, const std::string& what) {
    throw std::invalid_argument("risk parameters: " + key + ": " + what);
  };
  if (!(cutoff_m >= 0.0) || !std::isfinite(cutoff_m)) bad("cutoff_m", "must be a finite number >= 0");
  // Beyond ~37 sigma every tail mass underflows; 30 keeps collision_probability_bound() strict.
  if (!(tail_sigma >= 3.0 && tail_sigma <= 30.0)) bad("tail_sigma", "must be a number in [3, 30]");
  if (!(sigma_floor_m > 0.0) || !std::isfinite(sigma_floor_m)) bad("sigma_floor_m", "must be > 0");
  if (!(zero_covariance_m2 > 0.0) || !std::isfinite(zero_covariance_m2)) bad("zero_covariance_m2", "must be > 0");
  const core::Mat2& g = ground_truth_covariance;
  if (!g.allFinite() || std::abs(g(0, 1) - g(1, 0)) > 1e-12 || !(g(0, 0) > 0.0) ||
      !(g(0, 0) * g(1, 1) - g(0, 1) * g(1, 0) > 0.0)) {
    bad("ground_truth_covariance_m2", "must be a symmetric positive-definite 2x2 matrix");
  }
  if (!(cc_th1 >= 0.0 && cc_th1 < 1.0)) bad("collision_check.cc_th1", "must be in [0, 1)");
  if (!(cc_th2 >= 0.0 && cc_th2 < 1.0)) bad("collision_check.cc_th2", "must be in [0, 1)");
  if (eu_check != CheckVariant::ic && eu_check != CheckVariant::mc) bad("collision_check.eu_variant", "must be ic or mc");
  if (!(harm.min_obstacle_mass_kg > 0.0)) bad("harm.min_obstacle_mass_kg", "must be > 0");
}

RiskParameters parse_risk_parameters(std::string_view yaml_text, std::string_view source) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(std::string(source) + ": not valid YAML: " + e.what());
  }
  RiskParameters p;
  if (root.IsNull()) return p;
  if (!root.IsMap()) fail(source, "<root>", "must be a map");
  YAML::Node r = root["risk"] ? root["risk"] : root;
  if (!r.IsMap()) fail(source, "risk", "must be a map");
  reject_unknown(r, {"model", "cutoff_m", "tail_sigma", "sigma_floor_m", "zero_covariance_m2",
                     "ground_truth_covariance_m2", "harm", "collision_check"},
                 source, "");
  if (r["model"]) p.model = text(r["model"], source, "model");
  if (r["cutoff_m"]) p.cutoff_m = number(r["cutoff_m"], source, "cutoff_m");
  if (r["tail_sigma"]) p.tail_sigma = number(r["tail_sigma"], source, "tail_sigma");
  if (r["sigma_floor_m"]) p.sigma_floor_m = number(r["sigma_floor_m"], source, "sigma_floor_m");
  if (r["zero_covariance_m2"]) p.zero_covariance_m2 = number(r["zero_covariance_m2"], source, "zero_covariance_m2");
  if (const YAML::Node g = r["ground_truth_covariance_m2"]) {
    if (!g.IsSequence() || g.size() != 2 || !g[0].IsSequence() || g[0].size() != 2 || !g[1].IsSequence() ||
        g[1].size() != 2) {
      fail(source, "ground_truth_covariance_m2", "must be [[xx, xy], [yx, yy]]");
    }
    for (std::size_t i = 0; i < 2; ++i) {
      for (std::size_t j = 0; j < 2; ++j) {
        p.ground_truth_covariance(static_cast<int>(i), static_cast<int>(j)) =
            number(g[i][j], source, "ground_truth_covariance_m2[" + std::to_string(i) + "][" + std::to_string(j) + "]");
      }
    }
  }
  if (const YAML::Node h = r["harm"]) {
    if (!h.IsMap()) fail(source, "harm", "must be a map");
    reject_unknown(h, {"model", "combination", "min_obstacle_mass_kg"}, source, "harm.");
    if (h["model"]) {
      p.harm.model = choice(h["model"], source, "harm.model", parse_harm_model,
                            "reduced_symmetric, reduced_asymmetric or ignore_angle");
    }
    if (h["combination"]) {
      p.harm.combination = choice(h["combination"], source, "harm.combination", parse_harm_combination,
                                  "sum, max, ego or obstacle");
    }
    if (h["min_obstacle_mass_kg"]) p.harm.min_obstacle_mass_kg = number(h["min_obstacle_mass_kg"], source, "harm.min_obstacle_mass_kg");
  }
  if (const YAML::Node c = r["collision_check"]) {
    if (!c.IsMap()) fail(source, "collision_check", "must be a map");
    reject_unknown(c, {"cc_th1", "cc_th2", "eu_variant"}, source, "collision_check.");
    if (c["cc_th1"]) p.cc_th1 = number(c["cc_th1"], source, "collision_check.cc_th1");
    if (c["cc_th2"]) p.cc_th2 = number(c["cc_th2"], source, "collision_check.cc_th2");
    if (c["eu_variant"]) {
      p.eu_check = choice(c["eu_variant"], source, "collision_check.eu_variant", parse_check_variant, "ic or mc");
    }
  }
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(source) + ": " + e.what());
  }
  return p;
}

RiskParameters load_risk_parameters(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_risk_parameters(ss.str(), path);
}

}  // namespace uap::risk
