// Methods by name: one method of the paper = one entry of scenarios/experiments/methods.yaml
// (planner, predictor and risk model by type name). Types are resolved through factory registries
// that packages add to; nothing about methods is hard-coded in switch chains (DESIGN §3).
#pragma once

#include "uap_core/planner.hpp"
#include "uap_core/prediction.hpp"
#include "uap_core/risk_model.hpp"
#include "uap_scenario/model.hpp"

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace uap::sim {

/// The sampling planner's lattice preset when a method names neither `lattice` nor
/// `planner_config` (uap_sampling_planner: "paper" or "goal_directed"; README "Planners").
inline constexpr const char* kDefaultLattice = "goal_directed";

struct MethodSpec {
  std::string name;
  std::string planner = "sampling";  ///< planner type; `--planner` overrides it unless `planner_fixed`
  bool planner_fixed = false;        ///< the method brings its own planner (e.g. witness)
  std::string predictor = "none";    ///< predictor type ("none" = no prediction)
  std::string risk = "none";         ///< risk model type ("none" = no risk model)
  std::string description;
  std::map<std::string, std::string> params;  ///< further scalar keys, for the factories
};

/// What a factory may use to build a method's parts for one scenario.
struct MethodContext {
  const scenario::Scenario* scenario = nullptr;
  std::filesystem::path scenario_file;  ///< may be empty for in-memory scenarios
  int planning_problem_id = -1;
};

struct MethodInstance {
  std::unique_ptr<core::TrajectoryPlanner> planner;
  std::unique_ptr<core::Predictor> predictor;  ///< null for "none"
  std::unique_ptr<core::RiskModel> risk;       ///< null for "none"
  /// The "ground_truth" risk type when registered (for the risk (ground truth) curve), else null.
  std::unique_ptr<core::RiskModel> ground_truth_risk;
};

using PlannerFactory = std::function<std::unique_ptr<core::TrajectoryPlanner>(const MethodSpec&, const MethodContext&)>;
using PredictorFactory = std::function<std::unique_ptr<core::Predictor>(const MethodSpec&, const MethodContext&)>;
using RiskFactory = std::function<std::unique_ptr<core::RiskModel>(const MethodSpec&, const MethodContext&)>;

/// Registers a type (replacing one of the same name). Built in: planner "solution_replay" (the
/// witness: replays `<scenario>.solution.xml`), predictor "none", risk "none".
void register_planner(const std::string& type, PlannerFactory factory);
void register_predictor(const std::string& type, PredictorFactory factory);
void register_risk_model(const std::string& type, RiskFactory factory);
/// Declares a parameter key a registered factory reads from its MethodSpec::params. A methods file
/// may use only MethodSpec's fields and the declared keys (built in: planner_config,
/// refiner_config, risk_config, lattice, model, members, covariance, oracle_variance_m2); any other
/// key is refused as a misspelling.
void register_method_parameter(const std::string& key);
[[nodiscard]] std::vector<std::string> planner_types();

class MethodRegistry {
 public:
  /// Reads a methods.yaml file. Throws std::runtime_error naming the file and the entry.
  [[nodiscard]] static MethodRegistry load(const std::filesystem::path& file);
  /// The default file: $UAP_METHODS, ./scenarios/experiments/methods.yaml, then the source tree's.
  [[nodiscard]] static std::filesystem::path default_file();

  /// Throws std::invalid_argument naming the method and listing the known ones, or naming the
  /// file, the method and a planner / predictor / risk model type no factory is registered for.
  [[nodiscard]] const MethodSpec& spec(const std::string& name) const;
  [[nodiscard]] std::vector<std::string> names() const;
  [[nodiscard]] const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
  std::vector<MethodSpec> methods_;
};

/// Builds the method's planner, predictor and risk model for one scenario. `planner_override`
/// (the `--planner` option) replaces the planner type unless the method fixes it. Throws
/// std::invalid_argument for an unregistered type, std::runtime_error when a factory fails (e.g.
/// the witness finds no solution file).
[[nodiscard]] MethodInstance instantiate(const MethodSpec& spec, const MethodContext& context,
                                         const std::string& planner_override = "");

}  // namespace uap::sim
