// Harm of a collision (paper eq. 5, after Geisslinger et al. 2023): logistic injury models of the
// mass-weighted change of velocity, the impact angle from the relative position, obstacle masses.
#pragma once

#include "uap_core/obstacle_type.hpp"

#include <optional>
#include <string_view>

namespace uap::risk {

/// Which logistic injury model turns Delta v into a harm for vehicle occupants.
enum class HarmModel { reduced_symmetric, reduced_asymmetric, ignore_angle };
/// How the harms of the two parties of one collision combine into H.
enum class HarmCombination { sum, max, ego, obstacle };

[[nodiscard]] std::string_view to_string(HarmModel m);
[[nodiscard]] std::optional<HarmModel> parse_harm_model(std::string_view s);
[[nodiscard]] std::string_view to_string(HarmCombination c);
[[nodiscard]] std::optional<HarmCombination> parse_harm_combination(std::string_view s);

struct HarmParameters {
  HarmModel model = HarmModel::reduced_symmetric;
  HarmCombination combination = HarmCombination::sum;
  double min_obstacle_mass_kg = 50.0;  ///< floor of the car-like mass regression for tiny footprints
};

/// Impact area of a collision as seen from one vehicle, from the angle (vehicle frame, CCW) at
/// which the other one lies: front |a| < 45 deg, rear |a| > 135 deg, left (driver) / right side.
enum class ImpactArea { front, left, right, rear };
[[nodiscard]] ImpactArea impact_area(double angle_rad);

/// Logistic injury probability of a vehicle occupant, Delta v in m/s.
[[nodiscard]] double occupant_injury(double delta_v_mps, ImpactArea area, HarmModel model);
/// Injury probability of an unprotected road user (pedestrian MAIS3+ model).
[[nodiscard]] double unprotected_injury(double delta_v_mps);
/// Harm of driving into the road boundary or a static obstacle at `speed_mps` (ignore-angle model).
[[nodiscard]] double boundary_harm(double speed_mps);

/// Obstacles whose collision harm is 1 (static structures and the road boundary, and trains).
[[nodiscard]] bool has_unit_harm(core::ObstacleType t);
/// Obstacle mass by type; car-like types from the footprint regression -1333.5 + 526.9 (l w)^0.8.
[[nodiscard]] double obstacle_mass_kg(core::ObstacleType t, double length_m, double width_m,
                                      const HarmParameters& p = {});

/// Relative speed |v_e - v_o| of two velocity vectors given as speed and heading.
[[nodiscard]] double relative_speed(double v_ego, double yaw_ego, double v_obs, double yaw_obs);

/// Everything one collision's harm depends on.
struct CollisionState {
  double ego_x = 0.0, ego_y = 0.0, ego_yaw = 0.0, ego_v = 0.0, ego_mass_kg = 0.0;
  double obs_x = 0.0, obs_y = 0.0, obs_yaw = 0.0, obs_v = 0.0, obs_mass_kg = 0.0;
  core::ObstacleType obs_type = core::ObstacleType::car;
};

struct CollisionHarm {
  double ego = 0.0;       ///< injury probability of the ego's occupants
  double obstacle = 0.0;  ///< injury probability of the obstacle (occupants or unprotected user)
  double combined = 0.0;  ///< H, per HarmParameters::combination
};

/// Harm of a collision in the given state (eq. 5's H).
[[nodiscard]] CollisionHarm collision_harm(const CollisionState& s, const HarmParameters& p);

/// The state of collision_harm with headings as unit vectors (cos, sin), for the risk hot path.
struct HeadingCollisionState {
  double ego_x = 0.0, ego_y = 0.0, ego_cos = 1.0, ego_sin = 0.0, ego_v = 0.0, ego_mass_kg = 0.0;
  double obs_x = 0.0, obs_y = 0.0, obs_cos = 1.0, obs_sin = 0.0, obs_v = 0.0, obs_mass_kg = 0.0;
  core::ObstacleType obs_type = core::ObstacleType::car;
};

/// collision_harm(s, p).combined without trigonometric calls: cos(psi_o - psi_e) from the unit
/// vectors, the impact areas from the other party's position in each vehicle's frame (front when
/// ahead by more than sideways, rear when behind by more than sideways). Equal to collision_harm
/// except exactly on the 45 / 135 degree area boundaries and for coincident centres (front here).
[[nodiscard]] double collision_harm_combined(const HeadingCollisionState& s, const HarmParameters& p);

/// collision_harm_combined() in two halves, so the risk hot path can evaluate the exponentials of
/// many pairs in one batch: the logistic arguments of the two parties' injury probabilities
/// (injury = 1 / (1 + exp(-logit)); logits[0] the ego's, logits[1] the obstacle's) and their
/// combination. Not for unit-harm obstacles.
void collision_harm_logits(const HeadingCollisionState& s, const HarmParameters& p, double* logits);
/// H from the two injury probabilities, per `c`.
[[nodiscard]] double combine_harm(double ego_injury, double obstacle_injury, HarmCombination c);

}  // namespace uap::risk
