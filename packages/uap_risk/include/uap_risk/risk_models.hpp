// Every uncertainty-aware risk model of the paper (SAU eq. 5; LAU wR / mlR / maxR eq. 7-10; EU
// calib / calib_sau / eu_only eq. 12-15 and avgR / maxR; comprehensive eq. 16, Algorithm 1;
// deterministic; risk (ground truth)) as one RiskModel class configured by a named spec, with the
// preliminary collision checks of Algorithm 2.
#pragma once

#include "uap_core/geometry.hpp"
#include "uap_core/prediction.hpp"
#include "uap_core/risk_model.hpp"
#include "uap_core/vehicle.hpp"
#include "uap_risk/collision_probability.hpp"
#include "uap_risk/parameters.hpp"

#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace uap::risk {

/// g_ale: how the K mode risks of one member combine.
enum class Aleatoric { wR, mlR, maxR };
/// g_epi: how the M member risks combine (weights 1/M).
enum class Epistemic { avgR, maxR };
[[nodiscard]] std::string_view to_string(Aleatoric a);
[[nodiscard]] std::string_view to_string(Epistemic e);

/// Which Gaussians of a PredictionSet a model integrates (members' x modes' "components").
enum class Components {
  all,               ///< every member x every mode (comprehensive)
  first_member,      ///< member 0, its K modes (LAU models)
  most_likely_modes, ///< each member's most likely mode (EU multimodal mechanism)
  single,            ///< member 0's most likely mode (SAU, deterministic, ground truth)
  integrated,        ///< per mode index the average over members of means, covariances and weights
  calibrated,        ///< one Gaussian by moment matching of all members and modes (eq. 12-14)
  calibrated_sau,    ///< one Gaussian: mixture mean, average covariance (eq. 12, 15)
  eu_only,           ///< one diagonal Gaussian fitted to the component means
};
[[nodiscard]] std::string_view to_string(Components c);

struct RiskModelSpec {
  std::string name;
  Components components = Components::all;
  Aleatoric aleatoric = Aleatoric::wR;
  Epistemic epistemic = Epistemic::avgR;
  std::optional<core::Mat2> covariance_override;  ///< deterministic / ground truth: a fixed Sigma
  CheckVariant check = CheckVariant::layered;
};

/// Every model name make_risk_model accepts: sau, deterministic, ground_truth, wR, mlR, maxR,
/// calib, calib_sau, eu_only, avgR, eu_maxR, comprehensive_<wR|mlR|maxR>_<avgR|maxR>.
[[nodiscard]] std::vector<std::string> risk_model_names();
/// The spec of a named model; throws std::invalid_argument listing the valid names.
[[nodiscard]] RiskModelSpec risk_model_spec(std::string_view name, const RiskParameters& parameters);

/// Obstacle states to use for harm (speed and heading of the velocity) instead of the motion of the
/// predicted means: states[t] belongs to prediction step t.
struct ObstacleMotion {
  int obstacle_id = -1;
  std::vector<core::State> states;
};

/// An obstacle's real future, for "risk (ground truth)".
struct ObstacleFuture {
  int obstacle_id = -1;
  core::ObstacleType type = core::ObstacleType::car;
  double length_m = 0.0;
  double width_m = 0.0;
  std::vector<core::State> states;  ///< states[t] at prediction step t (t0 + (t+1) dt)
};

/// The real futures as a PredictionSet (one member, one mode, covariance `cov`) to evaluate with
/// the ground_truth model.
[[nodiscard]] core::PredictionSet ground_truth_predictions(double t0_s, double dt_s,
                                                           std::span<const ObstacleFuture> futures,
                                                           const core::Mat2& cov);

/// Per component (member', mode') of one obstacle: collision probability, harm and P * H per step.
struct ComponentTrace {
  int member = 0;
  int mode = 0;
  double weight = 0.0;
  std::vector<double> p_collision;
  std::vector<double> harm;  ///< 0 where the pair was skipped (P = 0)
  std::vector<double> risk;  ///< P * H
  double max_risk = 0.0;     ///< C_r of this component: max over steps
};

struct ObstacleDetail {
  int obstacle_id = -1;
  int members = 0;  ///< members' of the model's components
  int modes = 0;    ///< modes' of the model's components
  std::vector<ComponentTrace> components;  ///< member-major
  std::vector<double> per_member;          ///< g_ale of each member'
  std::vector<double> per_mode;            ///< each mode' averaged over members'
  std::vector<double> per_step;            ///< P * H per step aggregated with g_ale, g_epi
  double risk = 0.0;                       ///< g_epi(g_ale(...)): this obstacle's contribution
};

struct RiskDetail {
  double total = 0.0;
  std::vector<ObstacleDetail> obstacles;
  [[nodiscard]] core::RiskResult to_result() const;
};

/// The preliminary check with its per-obstacle rates.
struct CheckDetail {
  core::PreliminaryCheckResult result;
  struct Obstacle {
    int obstacle_id = -1;
    std::vector<int> collides;        ///< per component (member-major): the mean trajectory hits the ego
    std::vector<double> member_rate;  ///< per member': sum_k w_k CC_k
    double rate = 0.0;                ///< average over members' of (member_rate > CC_th1)
    bool pass = true;                 ///< rate <= CC_th2
  };
  std::vector<Obstacle> obstacles;
};

/// One risk model of the paper. Prepare it once per planning cycle with the PredictionSet and the
/// ego vehicle, then evaluate any number of candidates: total() is allocation-free and skips every
/// step whose cheap upper bound on P * H cannot raise a component's running maximum (it equals
/// detail()'s total to ~1e-13, the accuracy of P); detail() returns the full breakdown. The RiskModel interface's evaluate() / preliminary_check()
/// prepare on their own when they see a different PredictionSet or ego (compared by value).
/// Calls on one instance are serialised by a mutex; total(..., Workspace&) is the lock-free form for
/// callers that evaluate from several threads.
class UncertaintyRiskModel final : public core::RiskModel {
 public:
  UncertaintyRiskModel(RiskModelSpec spec, RiskParameters parameters);
  ~UncertaintyRiskModel() override;
  UncertaintyRiskModel(const UncertaintyRiskModel&) = delete;
  UncertaintyRiskModel& operator=(const UncertaintyRiskModel&) = delete;

  [[nodiscard]] std::string_view name() const override { return spec_.name; }
  [[nodiscard]] const RiskModelSpec& spec() const { return spec_; }
  [[nodiscard]] const RiskParameters& parameters() const { return params_; }

  /// core::RiskModel: binds this cycle's predictions and the ego vehicle and precomputes every
  /// per-step, per-Gaussian quantity. Throws std::invalid_argument when the predictions or the
  /// vehicle are invalid (core validate()). Harm uses the motion of the predicted means (and
  /// ObstaclePrediction::initial_speed() at step 0).
  void prepare(const core::PredictionSet& predictions, const core::VehicleParameters& ego) override;
  /// As above; `motion` optionally gives obstacle speeds/headings per step for harm.
  void prepare(const core::PredictionSet& predictions, const core::VehicleParameters& ego,
               std::span<const ObstacleMotion> motion);
  [[nodiscard]] bool prepared() const;
  /// The ego vehicle of the last prepare() (throws std::logic_error when not prepared).
  [[nodiscard]] const core::VehicleParameters& ego() const;

  /// Scratch buffers of one evaluating thread (opaque; sized on first use, then reused).
  struct Workspace;
  struct WorkspaceDeleter {
    void operator()(Workspace* w) const;
  };
  using WorkspacePtr = std::unique_ptr<Workspace, WorkspaceDeleter>;
  [[nodiscard]] WorkspacePtr make_workspace() const;

  /// core::RiskModel: C_r of one candidate against the prepared predictions and ego (no allocation;
  /// throws std::logic_error when not prepared).
  [[nodiscard]] double total(const core::Trajectory& trajectory) const override;
  /// The same with the caller's workspace (no lock; no allocation after the workspace's first use).
  [[nodiscard]] double total(const core::Trajectory& trajectory, Workspace& workspace) const;
  /// The full breakdown against the prepared predictions.
  [[nodiscard]] RiskDetail detail(const core::Trajectory& trajectory) const;
  /// Algorithm 2's preliminary check against the prepared predictions, with its rates.
  [[nodiscard]] CheckDetail check(const core::Trajectory& trajectory) const;
  /// core::RiskModel: the preliminary check against the prepared predictions (check() without its rates).
  [[nodiscard]] core::PreliminaryCheckResult preliminary_check(const core::Trajectory& trajectory) const override {
    return check(trajectory).result;
  }

  [[nodiscard]] core::RiskResult evaluate(const core::Trajectory& trajectory, const core::VehicleParameters& ego,
                                          const core::PredictionSet& predictions) const override;
  [[nodiscard]] core::PreliminaryCheckResult preliminary_check(const core::Trajectory& trajectory,
                                                               const core::VehicleParameters& ego,
                                                               const core::PredictionSet& predictions) const override;

  struct Prepared;  // defined in src/risk_models_internal.hpp

 private:
  // caller holds mutex_; re-prepares when the predictions or the ego differ from the prepared ones
  void ensure_prepared(const core::PredictionSet& predictions, const core::VehicleParameters& ego) const;

  RiskModelSpec spec_;
  RiskParameters params_;
  mutable std::unique_ptr<Prepared> prepared_;  // rebuilt by the interface when the predictions change
  mutable WorkspacePtr workspace_;
  mutable std::mutex mutex_;
};

/// The named model with the given parameters; throws std::invalid_argument for unknown names.
[[nodiscard]] std::unique_ptr<UncertaintyRiskModel> make_risk_model(std::string_view name,
                                                                    const RiskParameters& parameters = {});
/// The model parameters.model names.
[[nodiscard]] std::unique_ptr<UncertaintyRiskModel> make_risk_model(const RiskParameters& parameters);

}  // namespace uap::risk
