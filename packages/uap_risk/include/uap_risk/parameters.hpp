// Parameters of the risk models (defaults here, documented in config/risk.yaml and the README),
// and their YAML loader.
#pragma once

#include "uap_core/geometry.hpp"
#include "uap_risk/harm.hpp"

#include <optional>
#include <string>
#include <string_view>

namespace uap::risk {

/// Which representative (mean) trajectories Algorithm 2's preliminary check uses.
enum class CheckVariant {
  none,     ///< no check (always passes)
  sau,      ///< the single mean trajectory (member 0, most likely mode)
  lau,      ///< the K mode means of member 0, weighted rate > CC_th1
  ic,       ///< integrated: the members' mean trajectories averaged (per mode index), then as lau
  mc,       ///< every member checked (as lau, > CC_th1), the average over members > CC_th2
  layered,  ///< SAU&LAU&EU: per member the weighted mode rate > CC_th1, average over members > CC_th2
};
[[nodiscard]] std::string_view to_string(CheckVariant v);
[[nodiscard]] std::optional<CheckVariant> parse_check_variant(std::string_view s);

struct RiskParameters {
  std::string model = "comprehensive_wR_avgR";  ///< the model make_risk_model(parameters) builds
  double cutoff_m = 5.0;           ///< pairs whose footprints are farther apart than this are skipped [m]
  double tail_sigma = 8.0;         ///< Gaussians whose tail box (mean +- tail_sigma sigma) misses the ego are skipped [-]
  double sigma_floor_m = 1e-3;     ///< floor of a standard deviation in the ego rectangle frame [m]
  double zero_covariance_m2 = 0.1; ///< a (numerically) zero covariance is replaced by diag(v, v) [m^2]
  core::Mat2 ground_truth_covariance = core::Mat2::Identity() * 0.1;  ///< Sigma of "risk (ground truth)" [m^2]
  HarmParameters harm;
  double cc_th1 = 0.3;  ///< per member: weighted rate of colliding modes above this fails [-]
  double cc_th2 = 0.5;  ///< per obstacle: average over members of the failed members above this fails [-]
  CheckVariant eu_check = CheckVariant::mc;  ///< ic or mc, for the EU and comprehensive models

  /// Throws std::invalid_argument naming the parameter when a value is out of range.
  void validate() const;
};

/// Parses YAML text (the layout of config/risk.yaml; every key optional, unknown keys rejected).
/// `source` names the input in error messages. Throws std::invalid_argument.
[[nodiscard]] RiskParameters parse_risk_parameters(std::string_view yaml_text, std::string_view source = "<yaml>");
/// Loads a YAML file; throws std::invalid_argument naming the file.
[[nodiscard]] RiskParameters load_risk_parameters(const std::string& path);

}  // namespace uap::risk
