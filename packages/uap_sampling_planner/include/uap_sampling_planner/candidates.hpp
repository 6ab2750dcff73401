// Frenet-lattice candidate generation: primary candidates (lateral quintic x longitudinal quartic)
// and emergency candidates (maximum braking / maximum acceleration), written into preallocated
// trajectories through ReferencePath::to_cartesian.
#pragma once

#include "uap_sampling_planner/config.hpp"
#include "uap_sampling_planner/cost.hpp"
#include "uap_sampling_planner/feasibility.hpp"
#include "uap_sampling_planner/polynomial.hpp"

#include "uap_core/planner.hpp"
#include "uap_core/reference_path.hpp"

#include <limits>
#include <vector>

namespace uap::planning {

enum class CandidateKind { primary, emergency_brake, emergency_accelerate };
/// The longitudinal family of a primary candidate.
enum class Longitudinal { velocity_keeping, short_velocity_keeping, position_target };
[[nodiscard]] std::string_view to_string(Longitudinal l);
[[nodiscard]] std::string_view to_string(CandidateKind k);

/// What the planner knows of one candidate beyond core::Candidate.
struct CandidateInfo {
  CandidateKind kind = CandidateKind::primary;
  double lateral_target_m = 0.0;  ///< end offset d
  double heading_offset_rad = 0.0; ///< heading against the path where the lateral profile ends (goal heading row; else 0)
  double end_speed_mps = 0.0;     ///< end velocity of the longitudinal profile
  Longitudinal longitudinal = Longitudinal::velocity_keeping;
  double end_time_s = 0.0;        ///< when the profile reaches its end velocity / target
  double end_s_m = 0.0;           ///< arc length at the horizon (spatial order of a family)
  bool low_speed = false;         ///< lateral profile planned over s
  Rejection rejection = Rejection::none;
  int off_road_step = -1;             ///< first step whose footprint leaves the road, -1 when none
  double mean_abs_offset_m = 0.0;     ///< C_g: mean |d| over the planned steps
  int collision_obstacle_id = -1;     ///< obstacle that failed the preliminary check
};

/// Start of the candidates in the Frenet frame, with lateral derivatives over t and over s.
struct FrenetStart {
  double s = 0.0, s_dot = 0.0, s_ddot = 0.0;
  double d = 0.0, d_prime = 0.0, d_pprime = 0.0;  ///< over s
  double d_dot = 0.0, d_ddot = 0.0;               ///< over t
  [[nodiscard]] static FrenetStart from(const core::FrenetState& f);
};

/// End velocities of the primary candidates (facts file "Sampling planner"):
/// v_max = min(v + a/2 T, v_limit), v_min = max(0.01, v - a T), widened to cover the goal
/// velocity interval, `count` evenly spaced values in [v_min, v_max] for end time T, plus the
/// current speed (clamped to [0, v_limit]) when `include_current`. Writes into `out` (cleared first).
void end_velocities(double v0_mps, const std::optional<core::Interval>& goal_velocity, double v_limit_mps,
                    double a_max_mps2, double T_s, int count, bool include_current, std::vector<double>& out);

/// The reference frame at one arc length: position, unit tangent, heading, curvature and its
/// derivative. Past either end of the path the frame continues straight along the end heading
/// (curvature 0), so candidates that run beyond a short route stay defined.
struct PathFrame {
  core::Vec2 p = core::Vec2::Zero();
  core::Vec2 t = core::Vec2::UnitX();
  double theta = 0.0;
  double kappa = 0.0;
  double dkappa = 0.0;
};
[[nodiscard]] PathFrame path_frame(const core::ReferencePath& reference, double s);

/// Frenet state -> Cartesian state in the frame `f` at f's arc length (the same formulas as
/// ReferencePath::to_cartesian, with the frame looked up once and shared by every candidate that
/// passes this arc length). Returns false where the frame folds (1 - kappa d <= 1e-6). `heading`,
/// when given, receives (cos yaw, sin yaw) without further trigonometry.
[[nodiscard]] bool frenet_to_cartesian(const PathFrame& f, const core::FrenetState& fs, double t_s, core::State& out,
                                       core::Vec2* heading = nullptr);

/// Generates every candidate of one cycle into caller-owned buffers that keep their capacity
/// across cycles (no allocation per candidate after the first cycle). Candidates sharing a
/// longitudinal profile (one end velocity, or one emergency set) share its reference frames, so
/// the path is looked up once per profile and step rather than once per candidate and step.
class CandidateGenerator {
 public:
  explicit CandidateGenerator(const SamplingPlannerConfig& config);

  /// Fills `candidates` / `info` (resized to primary + emergency count) from the current state
  /// `ego` (states[0] of every candidate) and its Frenet start. Primary candidate i * V + j has
  /// lateral target i and end velocity j (V end velocities); the emergency ones follow (braking,
  /// then accelerating). With `limits`, each step is checked for feasibility as it is converted and
  /// a candidate stops at its first infeasible step (info.rejection set; the remaining states hold
  /// the last feasible position at standstill), which saves the conversions nobody will execute.
  /// With `headings`, the unit heading vector of every state goes there (candidate c's step k at
  /// c * (horizon_steps + 1) + k), for the road-boundary check.
  void generate(const core::ReferencePath& reference, const FrenetStart& start, const core::State& ego,
                const core::VehicleParameters& vehicle, const GoalTarget& goal,
                std::vector<core::Candidate>& candidates, std::vector<CandidateInfo>& info,
                const FeasibilityLimits* limits = nullptr, std::vector<core::Vec2>* headings = nullptr);

  [[nodiscard]] const std::vector<double>& lateral_targets() const { return lateral_; }
  /// The longitudinal profiles of the last generate(), one per primary candidate column.
  [[nodiscard]] std::size_t longitudinal_count() const { return profiles_.size(); }

  /// The lateral offset C_g measures against at arc length s (set by the last generate()): 0, or
  /// near a goal beside the path the middle of the goal's lateral range.
  [[nodiscard]] double offset_reference(double s) const {
    return s >= goal_lead_s_ ? goal_d_ : 0.0;
  }

 private:
  struct LonState {
    double s, s_dot, s_ddot;
  };
  struct Profile {
    Longitudinal kind = Longitudinal::velocity_keeping;
    double v_end = 0.0;
    double T = 0.0;
    double s_target = 0.0;  // position targets only
  };
  /// The profiles of this cycle (velocity keeping, short velocity keeping, position targets).
  void plan_profiles(const FrenetStart& start, const GoalTarget& goal, double v_limit, double a_range);
  /// Quartic s(t) to (v_end, 0) at T (velocity keeping) or quintic to (s_target, v_end, 0) at T
  /// (position target), then constant v_end, into lon_.
  void primary_profile(const FrenetStart& start, const Profile& p);
  /// Constant deceleration to standstill (brake) or acceleration at the switching-speed limit up
  /// to v_limit (accelerate), into lon_.
  void emergency_profile(const FrenetStart& start, const core::VehicleParameters& vehicle, CandidateKind kind,
                         double v_limit_mps);
  /// Looks up the reference frame at every step of lon_ into frames_.
  void fill_frames(const core::ReferencePath& reference);
  /// Where a lateral profile ends: offset d, heading against the path there, and the arc length
  /// at which it ends (NaN: at the horizon over t, over the whole travelled distance over s).
  /// Past its end the offset keeps the end slope (0 for a heading parallel to the path).
  struct LateralEnd {
    double d_m = 0.0;
    double heading_offset_rad = 0.0;
    double s_end_m = std::numeric_limits<double>::quiet_NaN();
    double time_s = std::numeric_limits<double>::quiet_NaN();  ///< end time of a short row (NaN: as above)
  };
  /// The goal heading row's end for the current lon_ / frames_ (see goal_heading_target).
  [[nodiscard]] LateralEnd goal_heading_end(const GoalTarget& goal) const;
  /// One candidate on the current lon_ / frames_: lateral quintic to `end` over t, or over the
  /// travelled distance when `lateral_over_s`.
  void lateral(const FrenetStart& start, const core::State& ego, const LateralEnd& end, bool lateral_over_s,
               core::Candidate& out, CandidateInfo& info, core::Vec2* headings) const;

  SamplingPlannerConfig config_;
  const FeasibilityLimits* limits_ = nullptr;  // set during generate()
  double start_t_ = 0.0;                       // set during generate()
  double goal_d_ = 0.0;                                       // set during generate()
  double goal_lead_s_ = std::numeric_limits<double>::infinity();  // s from which goal_d_ applies
  int steps_ = 0;
  std::vector<double> lateral_;
  std::vector<double> lateral_time_;  // per lateral row: its end time (NaN: the horizon)
  std::size_t heading_row_ = 0;       // index of the goal heading row in lateral_ (with goal_heading_target)
  std::vector<double> velocities_;  // scratch of end_velocities
  std::vector<Profile> profiles_;
  std::vector<LonState> lon_;  // scratch: one longitudinal profile, steps + 1 entries
  std::vector<PathFrame> frames_;  // scratch: the reference frame at each step of lon_
};

}  // namespace uap::planning
