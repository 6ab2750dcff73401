// The risk models by name: every model name of the paper's tables (sau, deterministic, ground_truth;
// wR / mlR / maxR; calib, calib_sau, eu_only; avgR, eu_maxR; comprehensive_<g_ale>_<g_epi>) to its
// RiskModelSpec (components, g_ale, g_epi, check), and make_risk_model.
#include "uap_risk/risk_models.hpp"

#include <stdexcept>

namespace uap::risk {

std::string_view to_string(Aleatoric a) {
  switch (a) {
    case Aleatoric::wR: return "wR";
    case Aleatoric::mlR: return "mlR";
    case Aleatoric::maxR: return "maxR";
  }
  return "unknown";
}

std::string_view to_string(Epistemic e) { return e == Epistemic::avgR ? "avgR" : "maxR"; }

std::string_view to_string(Components c) {
  switch (c) {
    case Components::all: return "all";
    case Components::first_member: return "first_member";
    case Components::most_likely_modes: return "most_likely_modes";
    case Components::single: return "single";
    case Components::integrated: return "integrated";
    case Components::calibrated: return "calibrated";
    case Components::calibrated_sau: return "calibrated_sau";
    case Components::eu_only: return "eu_only";
  }
  return "unknown";
}

std::vector<std::string> risk_model_names() {
  std::vector<std::string> names{"sau", "deterministic", "ground_truth", "wR", "mlR", "maxR", "calib",
                                 "calib_sau", "eu_only", "avgR", "eu_maxR"};
  for (const char* a : {"wR", "mlR", "maxR"}) {
    for (const char* e : {"avgR", "maxR"}) names.push_back(std::string("comprehensive_") + a + "_" + e);
  }
  return names;
}

RiskModelSpec risk_model_spec(std::string_view name, const RiskParameters& parameters) {
  RiskModelSpec s;
  s.name = std::string(name);
  const CheckVariant eu = parameters.eu_check;
  if (name == "sau" || name == "deterministic" || name == "ground_truth") {
    s.components = Components::single;
    s.check = CheckVariant::sau;
    if (name == "deterministic") s.covariance_override = core::default_deterministic_covariance();
    if (name == "ground_truth") s.covariance_override = parameters.ground_truth_covariance;
    return s;
  }
  for (const auto a : {Aleatoric::wR, Aleatoric::mlR, Aleatoric::maxR}) {
    if (name == to_string(a)) {
      s.components = Components::first_member;
      s.aleatoric = a;
      s.check = CheckVariant::lau;
      return s;
    }
    for (const auto e : {Epistemic::avgR, Epistemic::maxR}) {
      if (name == "comprehensive_" + std::string(to_string(a)) + "_" + std::string(to_string(e))) {
        s.components = Components::all;
        s.aleatoric = a;
        s.epistemic = e;
        s.check = eu == CheckVariant::ic ? CheckVariant::ic : CheckVariant::layered;
        return s;
      }
    }
  }
  if (name == "calib" || name == "calib_sau" || name == "eu_only") {
    s.components = name == "calib"       ? Components::calibrated
                   : name == "calib_sau" ? Components::calibrated_sau
                                         : Components::eu_only;
    s.check = CheckVariant::ic;
    return s;
  }
  if (name == "avgR" || name == "eu_maxR") {
    s.components = Components::most_likely_modes;
    s.epistemic = name == "avgR" ? Epistemic::avgR : Epistemic::maxR;
    s.check = eu;
    return s;
  }
  std::string valid;
  for (const auto& n : risk_model_names()) valid += (valid.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown risk model '" + std::string(name) + "' (valid: " + valid + ")");
}

std::unique_ptr<UncertaintyRiskModel> make_risk_model(std::string_view name, const RiskParameters& parameters) {
  return std::make_unique<UncertaintyRiskModel>(risk_model_spec(name, parameters), parameters);
}

std::unique_ptr<UncertaintyRiskModel> make_risk_model(const RiskParameters& parameters) {
  return make_risk_model(parameters.model, parameters);
}

}  // namespace uap::risk
