// Logistic injury models and the harm of one collision (REFERENCE_FACTS "Harm").
#include "uap_risk/harm.hpp"

#include "uap_core/enum_names.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace uap::risk {

namespace {

constexpr double kPi = std::numbers::pi;

double logistic(double z) { return 1.0 / (1.0 + std::exp(-z)); }

double wrap(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  return a - kPi;
}

constexpr core::EnumName<HarmModel> kModels[] = {
    {HarmModel::reduced_symmetric, "reduced_symmetric"},
    {HarmModel::reduced_asymmetric, "reduced_asymmetric"},
    {HarmModel::ignore_angle, "ignore_angle"},
};
constexpr core::EnumName<HarmCombination> kCombinations[] = {
    {HarmCombination::sum, "sum"},
    {HarmCombination::max, "max"},
    {HarmCombination::ego, "ego"},
    {HarmCombination::obstacle, "obstacle"},
};

}  // namespace

std::string_view to_string(HarmModel m) { return core::enum_name(kModels, m, "unknown"); }
std::optional<HarmModel> parse_harm_model(std::string_view s) { return core::enum_from_name(kModels, s); }
std::string_view to_string(HarmCombination c) { return core::enum_name(kCombinations, c, "unknown"); }
std::optional<HarmCombination> parse_harm_combination(std::string_view s) { return core::enum_from_name(kCombinations, s); }

ImpactArea impact_area(double angle_rad) {
  const double a = wrap(angle_rad);
  const double quarter = kPi / 4.0;
  if (std::abs(a) < quarter) return ImpactArea::front;
  if (std::abs(a) > 3.0 * quarter) return ImpactArea::rear;
  return a > 0.0 ? ImpactArea::left : ImpactArea::right;
}

double occupant_injury(double delta_v_mps, ImpactArea area, HarmModel model) {
  switch (model) {
    case HarmModel::ignore_angle:
      return logistic(-4.591 + 0.185 * delta_v_mps);
    case HarmModel::reduced_symmetric: {
      const double area_term = area == ImpactArea::front ? 0.0 : area == ImpactArea::rear ? -0.431 : 0.244;
      return logistic(-4.457 + 0.177 * delta_v_mps + area_term);
    }
    case HarmModel::reduced_asymmetric: {
      // The driver sits on the left (continental traffic).
      double area_term = 0.0;
      if (area == ImpactArea::left) area_term = 0.250;
      if (area == ImpactArea::right) area_term = 0.259;
      if (area == ImpactArea::rear) area_term = -0.445;
      return logistic(-4.476 + 0.179 * delta_v_mps + area_term);
    }
  }
  return 0.0;
}

double unprotected_injury(double delta_v_mps) { return 1.0 / (1.0 + std::exp(3.164 - 0.288 * delta_v_mps)); }

double boundary_harm(double speed_mps) { return occupant_injury(std::abs(speed_mps), ImpactArea::front, HarmModel::ignore_angle); }

bool has_unit_harm(core::ObstacleType t) {
  using core::ObstacleType;
  switch (t) {
    case ObstacleType::construction_zone:
    case ObstacleType::road_boundary:
    case ObstacleType::building:
    case ObstacleType::pillar:
    case ObstacleType::median_strip:
    case ObstacleType::train:
      return true;
    default:
      return false;
  }
}

double obstacle_mass_kg(core::ObstacleType t, double length_m, double width_m, const HarmParameters& p) {
  using core::ObstacleType;
  switch (t) {
    case ObstacleType::truck: return 25000.0;
    case ObstacleType::bus: return 13000.0;
    case ObstacleType::motorcycle: return 250.0;
    case ObstacleType::bicycle: return 90.0;
    case ObstacleType::pedestrian: return 75.0;
    default: break;
  }
  const double area = std::max(0.0, length_m * width_m);
  return std::max(p.min_obstacle_mass_kg, -1333.5 + 526.9 * std::pow(area, 0.8));
}

double relative_speed(double v_ego, double yaw_ego, double v_obs, double yaw_obs) {
  const double sq = v_ego * v_ego + v_obs * v_obs - 2.0 * v_ego * v_obs * std::cos(yaw_obs - yaw_ego);
  return std::sqrt(std::max(0.0, sq));
}

CollisionHarm collision_harm(const CollisionState& s, const HarmParameters& p) {
  CollisionHarm h;
  if (has_unit_harm(s.obs_type)) {
    h.ego = 1.0;
    h.obstacle = 0.0;
    h.combined = 1.0;
    return h;
  }
  const double dv = relative_speed(s.ego_v, s.ego_yaw, s.obs_v, s.obs_yaw);
  const double total_mass = s.ego_mass_kg + s.obs_mass_kg;
  const double dv_ego = total_mass > 0.0 ? s.obs_mass_kg / total_mass * dv : 0.0;
  const double dv_obs = total_mass > 0.0 ? s.ego_mass_kg / total_mass * dv : 0.0;
  const double rel = std::atan2(s.obs_y - s.ego_y, s.obs_x - s.ego_x);
  h.ego = occupant_injury(dv_ego, impact_area(rel - s.ego_yaw), p.model);
  h.obstacle = core::is_vulnerable(s.obs_type) ? unprotected_injury(dv_obs)
                                               : occupant_injury(dv_obs, impact_area(kPi + rel - s.obs_yaw), p.model);
  switch (p.combination) {
    case HarmCombination::sum: h.combined = h.ego + h.obstacle; break;
    case HarmCombination::max: h.combined = std::max(h.ego, h.obstacle); break;
    case HarmCombination::ego: h.combined = h.ego; break;
    case HarmCombination::obstacle: h.combined = h.obstacle; break;
  }
  return h;
}

namespace {

/// Impact area of the party at (dl, dt) in a vehicle's frame (dl ahead, dt to the left).
ImpactArea area_in_frame(double dl, double dt) {
  const double side = std::abs(dt);
  if (dl > side || (dl == 0.0 && dt == 0.0)) return ImpactArea::front;
  if (-dl > side) return ImpactArea::rear;
  return dt > 0.0 ? ImpactArea::left : ImpactArea::right;
}

}  // namespace

namespace {

/// The logistic argument of occupant_injury().
double occupant_logit(double delta_v_mps, ImpactArea area, HarmModel model) {
  switch (model) {
    case HarmModel::ignore_angle:
      return -4.591 + 0.185 * delta_v_mps;
    case HarmModel::reduced_symmetric: {
      const double area_term = area == ImpactArea::front ? 0.0 : area == ImpactArea::rear ? -0.431 : 0.244;
      return -4.457 + 0.177 * delta_v_mps + area_term;
    }
    case HarmModel::reduced_asymmetric: {
      double area_term = 0.0;
      if (area == ImpactArea::left) area_term = 0.250;
      if (area == ImpactArea::right) area_term = 0.259;
      if (area == ImpactArea::rear) area_term = -0.445;
      return -4.476 + 0.179 * delta_v_mps + area_term;
    }
  }
  return -1e3;
}

}  // namespace

void collision_harm_logits(const HeadingCollisionState& s, const HarmParameters& p, double* logits) {
  const double cos_rel = s.obs_cos * s.ego_cos + s.obs_sin * s.ego_sin;  // cos(psi_o - psi_e)
  const double sq = s.ego_v * s.ego_v + s.obs_v * s.obs_v - 2.0 * s.ego_v * s.obs_v * cos_rel;
  const double dv = std::sqrt(std::max(0.0, sq));
  const double total_mass = s.ego_mass_kg + s.obs_mass_kg;
  const double dv_ego = total_mass > 0.0 ? s.obs_mass_kg / total_mass * dv : 0.0;
  const double dv_obs = total_mass > 0.0 ? s.ego_mass_kg / total_mass * dv : 0.0;
  const double dx = s.obs_x - s.ego_x;
  const double dy = s.obs_y - s.ego_y;
  logits[0] = occupant_logit(dv_ego, area_in_frame(s.ego_cos * dx + s.ego_sin * dy, -s.ego_sin * dx + s.ego_cos * dy),
                         p.model);
  // The ego seen from the obstacle: -d in the obstacle's frame. Unprotected road users: the
  // pedestrian model 1 / (1 + exp(3.164 - 0.288 dv)).
  logits[1] = core::is_vulnerable(s.obs_type)
                   ? -3.164 + 0.288 * dv_obs
                   : occupant_logit(dv_obs, area_in_frame(-(s.obs_cos * dx + s.obs_sin * dy),
                                                          -(-s.obs_sin * dx + s.obs_cos * dy)),
                                    p.model);
}

double combine_harm(double ego, double obstacle, HarmCombination c) {
  switch (c) {
    case HarmCombination::sum: return ego + obstacle;
    case HarmCombination::max: return std::max(ego, obstacle);
    case HarmCombination::ego: return ego;
    case HarmCombination::obstacle: return obstacle;
  }
  return ego + obstacle;
}

double collision_harm_combined(const HeadingCollisionState& s, const HarmParameters& p) {
  if (has_unit_harm(s.obs_type)) return 1.0;
  double l[2];
  collision_harm_logits(s, p, l);
  return combine_harm(logistic(l[0]), logistic(l[1]), p.combination);
}

}  // namespace uap::risk
