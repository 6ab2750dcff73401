// Method registry (methods.yaml) and the planner / predictor / risk-model factory registries.
#include "uap_sim/methods.hpp"

#include "uap_core/yaml_file.hpp"
#include "uap_prediction/constant_velocity.hpp"
#include "uap_prediction/network_predictor.hpp"
#include "uap_risk/parameters.hpp"
#include "uap_risk/risk_models.hpp"
#include "uap_sampling_planner/sampling_planner.hpp"
#include "uap_sim/config_paths.hpp"
#include "uap_sim/oracle.hpp"
#include "uap_sim/refined_planner.hpp"
#include "uap_sim/replay_planner.hpp"
#include "uap_generator/solution.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>

namespace uap::sim {
namespace {

struct Registries {
  std::map<std::string, PlannerFactory> planners;
  std::map<std::string, PredictorFactory> predictors;
  std::map<std::string, RiskFactory> risks;
  /// The parameter keys some factory reads (a key of a methods-file entry that is none of these
  /// and not a field of MethodSpec is a misspelling, refused by MethodRegistry::load).
  std::set<std::string> parameter_keys{"planner_config", "refiner_config", "risk_config", "lattice", "model",
                                       "members", "covariance", "oracle_variance_m2"};
};

std::unique_ptr<core::TrajectoryPlanner> make_solution_replay(const MethodSpec& spec, const MethodContext& ctx) {
  if (ctx.scenario_file.empty()) {
    throw std::runtime_error("method " + spec.name + ": needs the scenario's file to find its solution");
  }
  const auto path = generator::solution_path_for(ctx.scenario_file);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw std::runtime_error("method " + spec.name + ": no solution file " + path.string() +
                             " (the witness replays generated scenarios only)");
  }
  generator::Solution s = generator::read_solution(path);
  if (ctx.planning_problem_id >= 0 && s.planning_problem_id != ctx.planning_problem_id) {
    throw std::runtime_error(path.string() + ": solution is for planning problem " +
                             std::to_string(s.planning_problem_id) + ", not " + std::to_string(ctx.planning_problem_id));
  }
  return std::make_unique<ReplayPlanner>(std::move(s.trajectory), s.first_step, spec.name);
}

// A config path from methods.yaml: absolute, or relative to the repository root.
std::filesystem::path resolve_config(const std::string& p) {
  const std::filesystem::path path(p);
  if (path.is_absolute()) return path;
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) return path;
  return source_repo_root() / path;
}

// A predictor's means and weights with every covariance replaced by the deterministic one
// (`covariance: fixed`): the "LAU only" / "EU only" rows keep the modes or members, not the spread.
class FixedCovariancePredictor final : public core::Predictor {
 public:
  explicit FixedCovariancePredictor(std::unique_ptr<core::Predictor> inner) : inner_(std::move(inner)) {}
  [[nodiscard]] std::string_view name() const override { return inner_->name(); }
  [[nodiscard]] core::PredictionSet predict(const std::vector<core::ObservedObstacle>& observed, double t0_s,
                                            int horizon_steps, double dt_s) override {
    core::PredictionSet p = inner_->predict(observed, t0_s, horizon_steps, dt_s);
    const core::Mat2 cov = core::default_deterministic_covariance();
    for (core::ObstaclePrediction& o : p.obstacles) {
      for (int m = 0; m < o.members(); ++m) {
        for (int k = 0; k < o.modes(); ++k) {
          for (int t = 0; t < o.steps(); ++t) o.at(m, k, t).cov = cov;
        }
      }
    }
    return p;
  }

 private:
  std::unique_ptr<core::Predictor> inner_;
};

/// The sampling planner's config of a method: its `planner_config` YAML, else the lattice preset
/// its `lattice` parameter names, else the product's default preset.
planning::SamplingPlannerConfig sampling_config_of(const MethodSpec& spec) {
  if (const auto it = spec.params.find("planner_config"); it != spec.params.end()) {
    return planning::load_sampling_planner_config(resolve_config(it->second).string());
  }
  const auto it = spec.params.find("lattice");
  try {
    return planning::sampling_planner_preset(it != spec.params.end() ? it->second : std::string(kDefaultLattice));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("method " + spec.name + ": lattice: " + e.what());
  }
}

Registries& registries() {
  static Registries r = [] {
    Registries x;
    // Built-in types. Other packages add theirs with register_*() before evaluating.
    x.planners["solution_replay"] = make_solution_replay;
    x.predictors["none"] = [](const MethodSpec&, const MethodContext&) { return std::unique_ptr<core::Predictor>(); };
    x.risks["none"] = [](const MethodSpec&, const MethodContext&) { return std::unique_ptr<core::RiskModel>(); };
    // The sampling planner (config: the method's `planner_config` YAML, else the defaults).
    x.planners["sampling"] = [](const MethodSpec& spec, const MethodContext&) -> std::unique_ptr<core::TrajectoryPlanner> {
      return std::make_unique<planning::SamplingPlanner>(sampling_config_of(spec));
    };
    // Sampling + Ipopt refinement (config: `planner_config` and `refiner_config` YAML, else the defaults).
    x.planners["refined"] = [](const MethodSpec& spec, const MethodContext&) -> std::unique_ptr<core::TrajectoryPlanner> {
      const planning::SamplingPlannerConfig sampling = sampling_config_of(spec);
      refiner::RefinerConfig refine;
      if (const auto it = spec.params.find("refiner_config"); it != spec.params.end()) {
        refine = refiner::load_refiner_config(resolve_config(it->second).string());
      }
      return std::make_unique<RefinedPlanner>(sampling, refine);
    };
    // Every risk model of uap_risk by its name (config: the method's `risk_config` YAML, else the defaults).
    for (const std::string& name : risk::risk_model_names()) {
      x.risks[name] = [name](const MethodSpec& spec, const MethodContext&) -> std::unique_ptr<core::RiskModel> {
        risk::RiskParameters params;
        if (const auto it = spec.params.find("risk_config"); it != spec.params.end()) {
          params = risk::load_risk_parameters(resolve_config(it->second).string());
        }
        return risk::make_risk_model(name, params);
      };
    }
    x.predictors["cv"] = [](const MethodSpec&, const MethodContext&) -> std::unique_ptr<core::Predictor> {
      return std::make_unique<prediction::ConstantVelocityPredictor>();
    };
    // The trained network / ensemble (`model`: the model folder, absolute or repository-relative;
    // optional `members`: use the first M members; optional `covariance: fixed` replaces every
    // predicted covariance by the deterministic one). Models are loaded once per process.
    x.predictors["network"] = [](const MethodSpec& spec, const MethodContext& ctx) -> std::unique_ptr<core::Predictor> {
      const auto it = spec.params.find("model");
      if (it == spec.params.end()) throw std::runtime_error("method " + spec.name + ": the network predictor needs `model: DIR`");
      if (ctx.scenario == nullptr) throw std::runtime_error("method " + spec.name + ": the network predictor needs the scenario's map");
      int members = 0;
      if (const auto m = spec.params.find("members"); m != spec.params.end()) {
        try {
          members = std::stoi(m->second);
        } catch (const std::exception&) {
          members = -1;
        }
        if (members < 1) throw std::runtime_error("method " + spec.name + ": members '" + m->second + "' is not a count >= 1");
      }
      static std::mutex mu;
      static std::map<std::string, std::shared_ptr<const prediction::Ensemble>> loaded;
      const std::string dir = resolve_config(it->second).string();
      std::shared_ptr<const prediction::Ensemble> model;
      {
        const std::lock_guard<std::mutex> lock(mu);
        auto& slot = loaded[dir + "#" + std::to_string(members)];
        if (!slot) slot = prediction::Ensemble::load(dir, members);
        model = slot;
      }
      auto net = std::make_unique<prediction::NetworkPredictor>(model, prediction::MapSegments::from_scenario(*ctx.scenario), spec.name);
      const auto cov = spec.params.find("covariance");
      if (cov == spec.params.end() || cov->second == "predicted") return net;
      if (cov->second != "fixed") {
        throw std::runtime_error("method " + spec.name + ": covariance '" + cov->second + "' is not predicted or fixed");
      }
      return std::make_unique<FixedCovariancePredictor>(std::move(net));
    };
    x.predictors["oracle"] = [](const MethodSpec& spec, const MethodContext& ctx) -> std::unique_ptr<core::Predictor> {
      if (ctx.scenario == nullptr) throw std::runtime_error("method " + spec.name + ": the oracle needs the scenario");
      core::Mat2 cov = OraclePredictor::default_covariance();
      if (const auto it = spec.params.find("oracle_variance_m2"); it != spec.params.end()) {
        cov = core::Mat2::Identity() * std::stod(it->second);
      }
      return std::make_unique<OraclePredictor>(*ctx.scenario, cov);
    };
    return x;
  }();
  return r;
}

template <class M>
std::string known_keys(const M& m) {
  std::string s;
  for (const auto& kv : m) s += (s.empty() ? "" : ", ") + kv.first;
  return s;
}

}  // namespace

void register_planner(const std::string& type, PlannerFactory factory) { registries().planners[type] = std::move(factory); }
void register_predictor(const std::string& type, PredictorFactory factory) {
  registries().predictors[type] = std::move(factory);
}
void register_risk_model(const std::string& type, RiskFactory factory) { registries().risks[type] = std::move(factory); }
void register_method_parameter(const std::string& key) { registries().parameter_keys.insert(key); }

std::vector<std::string> planner_types() {
  std::vector<std::string> out;
  for (const auto& kv : registries().planners) out.push_back(kv.first);
  return out;
}

namespace {

std::string unknown_key_message() {
  std::string known = "planner, planner_fixed, predictor, risk, description";
  for (const auto& k : registries().parameter_keys) known += ", " + k;
  return "unknown key (known: " + known + ")";
}

}  // namespace

MethodRegistry MethodRegistry::load(const std::filesystem::path& file) {
  MethodRegistry reg;
  reg.file_ = file;
  const YAML::Node methods = core::load_yaml_map(file, "methods", "methods");
  // A null, list or map key would otherwise end in yaml-cpp's "bad conversion", which names neither
  // the file nor the method (found by fuzz_method_file).
  const auto key_text = [&](const YAML::Node& key, const std::string& where) {
    if (!key.IsScalar()) {
      throw std::runtime_error(file.string() + ": " + where + ": line " + std::to_string(key.Mark().line + 1) +
                               ": a key that is empty, a list or a map (keys are plain names)");
    }
    return key.Scalar();
  };
  for (const auto& kv : methods) {
    MethodSpec m;
    m.name = key_text(kv.first, "methods");
    if (!kv.second.IsMap()) throw std::runtime_error(file.string() + ": method '" + m.name + "' is not a map");
    for (const auto& f : kv.second) {
      const std::string key = key_text(f.first, "method '" + m.name + "'");
      try {
        if (key == "planner") m.planner = f.second.as<std::string>();
        else if (key == "planner_fixed") m.planner_fixed = f.second.as<bool>();
        else if (key == "predictor") m.predictor = f.second.as<std::string>();
        else if (key == "risk") m.risk = f.second.as<std::string>();
        else if (key == "description") m.description = f.second.as<std::string>();
        else if (registries().parameter_keys.count(key) == 0) throw std::runtime_error(unknown_key_message());
        else if (f.second.IsScalar()) m.params[key] = f.second.as<std::string>();
        else throw std::runtime_error("value is not a scalar");
      } catch (const std::exception& e) {
        throw std::runtime_error(file.string() + ": method '" + m.name + "': key '" + key + "': " + e.what());
      }
    }
    reg.methods_.push_back(std::move(m));
  }
  return reg;
}

std::filesystem::path MethodRegistry::default_file() {
  if (const char* env = std::getenv("UAP_METHODS"); env != nullptr && *env != '\0') return env;
  const std::filesystem::path local = std::filesystem::path("scenarios") / "experiments" / "methods.yaml";
  std::error_code ec;
  if (std::filesystem::exists(local, ec)) return local;
  return source_repo_root() / "scenarios" / "experiments" / "methods.yaml";
}

const MethodSpec& MethodRegistry::spec(const std::string& name) const {
  for (const auto& m : methods_) {
    if (m.name != name) continue;
    // An unregistered type is the file's error, found before anything runs (not an error row per
    // scenario later).
    auto& r = registries();
    const auto check = [&](const char* what, const std::string& type, const auto& factories) {
      if (factories.count(type) == 0) {
        throw std::invalid_argument(file_.string() + ": method " + name + ": " + what + " type '" + type +
                                    "' is not available (have: " + known_keys(factories) + ")");
      }
    };
    check("planner", m.planner, r.planners);
    check("predictor", m.predictor, r.predictors);
    check("risk model", m.risk, r.risks);
    return m;
  }
  std::string known;
  for (const auto& m : methods_) known += (known.empty() ? "" : ", ") + m.name;
  throw std::invalid_argument(file_.string() + ": unknown method '" + name + "' (known: " + known + ")");
}

std::vector<std::string> MethodRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& m : methods_) out.push_back(m.name);
  return out;
}

MethodInstance instantiate(const MethodSpec& spec, const MethodContext& context, const std::string& planner_override) {
  auto& r = registries();
  const std::string planner = (!planner_override.empty() && !spec.planner_fixed) ? planner_override : spec.planner;
  const auto p = r.planners.find(planner);
  if (p == r.planners.end()) {
    throw std::invalid_argument("method " + spec.name + ": planner type '" + planner + "' is not available (have: " +
                                known_keys(r.planners) + ")");
  }
  const auto pr = r.predictors.find(spec.predictor);
  if (pr == r.predictors.end()) {
    throw std::invalid_argument("method " + spec.name + ": predictor type '" + spec.predictor +
                                "' is not available (have: " + known_keys(r.predictors) + ")");
  }
  const auto rk = r.risks.find(spec.risk);
  if (rk == r.risks.end()) {
    throw std::invalid_argument("method " + spec.name + ": risk model type '" + spec.risk +
                                "' is not available (have: " + known_keys(r.risks) + ")");
  }
  MethodInstance m;
  m.planner = p->second(spec, context);
  m.predictor = pr->second(spec, context);
  m.risk = rk->second(spec, context);
  if (const auto gt = r.risks.find("ground_truth"); gt != r.risks.end()) m.ground_truth_risk = gt->second(spec, context);
  return m;
}

}  // namespace uap::sim
