// One risk case as JSON (ego trajectory, obstacles, PredictionSet): parsed with path-naming
// validation and evaluated with every risk model; the engine of `uap risk --json FILE|-`.
// The schema is documented in the package README.
#pragma once

#include "uap_core/geometry.hpp"
#include "uap_core/prediction.hpp"
#include "uap_core/vehicle.hpp"
#include "uap_risk/parameters.hpp"
#include "uap_risk/risk_models.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <vector>

namespace uap::risk {

/// A parsed, validated case.
struct RiskCase {
  core::Trajectory ego;
  core::VehicleParameters vehicle;
  core::PredictionSet predictions;
  std::vector<ObstacleMotion> motion;    ///< obstacles with "states": their speed/heading for harm
  std::vector<ObstacleFuture> futures;   ///< the same states as real futures (ground truth)
  bool has_ground_truth = false;         ///< every obstacle has states for every step
  RiskParameters parameters;
};

/// Parses and validates a case. Throws std::invalid_argument "<json path>: <problem>", e.g.
/// "obstacles[1].prediction.members[0].modes[2].steps[4].cov: not positive definite".
[[nodiscard]] RiskCase parse_risk_case(const nlohmann::json& case_json);

/// Evaluates every model of risk_model_names() and every check variant on a parsed case.
[[nodiscard]] nlohmann::json evaluate_case(const RiskCase& risk_case);

/// parse_risk_case + evaluate_case: what `uap risk --json` prints.
[[nodiscard]] nlohmann::json evaluate_case(const nlohmann::json& case_json);

}  // namespace uap::risk
