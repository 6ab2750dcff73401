// The shared contracts' out-of-line parts: obstacle-type vocabulary, ObstaclePrediction, status names.
#include "uap_core/obstacle_type.hpp"
#include "uap_core/planner.hpp"
#include "uap_core/prediction.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace uap::core {

namespace {

constexpr std::array<std::pair<ObstacleType, std::string_view>, 16> kObstacleTypes{{
    {ObstacleType::unknown, "unknown"},
    {ObstacleType::car, "car"},
    {ObstacleType::truck, "truck"},
    {ObstacleType::bus, "bus"},
    {ObstacleType::bicycle, "bicycle"},
    {ObstacleType::pedestrian, "pedestrian"},
    {ObstacleType::priority_vehicle, "priorityVehicle"},
    {ObstacleType::parked_vehicle, "parkedVehicle"},
    {ObstacleType::construction_zone, "constructionZone"},
    {ObstacleType::train, "train"},
    {ObstacleType::road_boundary, "roadBoundary"},
    {ObstacleType::motorcycle, "motorcycle"},
    {ObstacleType::taxi, "taxi"},
    {ObstacleType::building, "building"},
    {ObstacleType::pillar, "pillar"},
    {ObstacleType::median_strip, "median_strip"},
}};

// Tolerances of validate(): a weight row may miss 1 by rounding of a softmax in float.
constexpr double kWeightSumTol = 1e-6;
constexpr double kCovTol = 1e-9;

std::string where(int id, int m, int k, int t) {
  std::ostringstream os;
  os << "obstacle " << id << " member " << m << " mode " << k;
  if (t >= 0) os << " step " << t;
  return os.str();
}

}  // namespace

std::string_view to_string(ObstacleType t) {
  for (const auto& [type, name] : kObstacleTypes) {
    if (type == t) return name;
  }
  return "unknown";
}

std::optional<ObstacleType> parse_obstacle_type(std::string_view s) {
  for (const auto& [type, name] : kObstacleTypes) {
    if (name == s) return type;
  }
  return std::nullopt;
}

bool is_vulnerable(ObstacleType t) { return t == ObstacleType::pedestrian || t == ObstacleType::bicycle; }

Mat2 default_deterministic_covariance() { return Mat2::Identity() * 0.1; }

ObstaclePrediction::ObstaclePrediction(int obstacle_id, ObstacleType type, double length_m, double width_m,
                                       int members, int modes, int steps)
    : obstacle_id_(obstacle_id),
      type_(type),
      length_m_(length_m),
      width_m_(width_m),
      members_(members),
      modes_(modes),
      steps_(steps) {
  if (members < 1 || modes < 1 || steps < 0) {
    throw std::invalid_argument("ObstaclePrediction: obstacle " + std::to_string(obstacle_id) +
                                " needs members >= 1, modes >= 1, steps >= 0 (got " + std::to_string(members) +
                                ", " + std::to_string(modes) + ", " + std::to_string(steps) + ")");
  }
  // Uniform mode weights until the predictor sets them, so a fresh prediction is valid.
  w_.assign(static_cast<std::size_t>(members) * static_cast<std::size_t>(modes), 1.0 / modes);
  g_.assign(static_cast<std::size_t>(members) * static_cast<std::size_t>(modes) * static_cast<std::size_t>(steps),
            Gaussian2{Vec2::Zero(), default_deterministic_covariance()});
}

double ObstaclePrediction::heading(int m, int k, int t) const {
  constexpr double kMinMove = 0.01;  // below 1 cm the direction of motion is noise
  if (steps_ == 0) return initial_heading_;
  // Step 0 has no predecessor in the set: its direction comes from the motion to step 1.
  if (t == 0) {
    if (steps_ > 1) {
      const Vec2 dp = at(m, k, 1).mean - at(m, k, 0).mean;
      if (dp.norm() >= kMinMove) return std::atan2(dp.y(), dp.x());
    }
    return initial_heading_;
  }
  for (int i = t; i >= 1; --i) {
    const Vec2 dp = at(m, k, i).mean - at(m, k, i - 1).mean;
    if (dp.norm() >= kMinMove) return std::atan2(dp.y(), dp.x());
  }
  return heading(m, k, 0);
}

const char* covariance_problem(const Mat2& cov) {
  if (!cov.allFinite()) return "is not finite";
  const double scale = std::max(1.0, cov.cwiseAbs().maxCoeff());
  if (std::abs(cov(0, 1) - cov(1, 0)) > kCovTol * scale) return "is not symmetric";
  // Strictly positive definite: the collision probability whitens with Sigma^-1/2. Deterministic
  // predictors fill default_deterministic_covariance(), never a zero matrix.
  const double det = cov(0, 0) * cov(1, 1) - cov(0, 1) * cov(1, 0);
  if (cov(0, 0) <= 0.0 || cov(1, 1) <= 0.0 || det <= kCovTol * scale * scale) return "is not positive definite";
  return nullptr;
}

void ObstaclePrediction::validate() const {
  const std::string id = std::to_string(obstacle_id_);
  if (!std::isfinite(length_m_) || !std::isfinite(width_m_) || length_m_ < 0.0 || width_m_ < 0.0) {
    throw std::invalid_argument("ObstaclePrediction: obstacle " + id + " has an invalid size");
  }
  if (w_.size() != static_cast<std::size_t>(members_ * modes_) ||
      g_.size() != static_cast<std::size_t>(members_ * modes_ * steps_)) {
    throw std::invalid_argument("ObstaclePrediction: obstacle " + id + " has inconsistent dimensions");
  }
  for (int m = 0; m < members_; ++m) {
    double sum = 0.0;
    for (int k = 0; k < modes_; ++k) {
      const double w = weight(m, k);
      if (!std::isfinite(w) || w < 0.0 || w > 1.0 + kWeightSumTol) {
        throw std::invalid_argument("ObstaclePrediction: " + where(obstacle_id_, m, k, -1) + " has weight " +
                                    std::to_string(w) + " outside [0, 1]");
      }
      sum += w;
    }
    if (std::abs(sum - 1.0) > kWeightSumTol) {
      throw std::invalid_argument("ObstaclePrediction: obstacle " + id + " member " + std::to_string(m) +
                                  " mode weights sum to " + std::to_string(sum) + ", not 1");
    }
  }
  for (int m = 0; m < members_; ++m) {
    for (int k = 0; k < modes_; ++k) {
      for (int t = 0; t < steps_; ++t) {
        const Gaussian2& g = at(m, k, t);
        if (!g.mean.allFinite()) {
          throw std::invalid_argument("ObstaclePrediction: " + where(obstacle_id_, m, k, t) + " has a non-finite mean");
        }
        if (const char* problem = covariance_problem(g.cov)) {
          throw std::invalid_argument("ObstaclePrediction: " + where(obstacle_id_, m, k, t) + " has a covariance that " +
                                      problem);
        }
      }
    }
  }
}

std::string_view to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::ok: return "ok";
    case PlanStatus::fallback: return "fallback";
    case PlanStatus::emergency: return "emergency";
    case PlanStatus::failed: return "failed";
  }
  return "unknown";
}

std::string_view to_string(CandidateTier t) {
  switch (t) {
    case CandidateTier::valid: return "valid";
    case CandidateTier::collision_check_failed: return "collision_check_failed";
    case CandidateTier::off_road: return "off_road";
    case CandidateTier::infeasible: return "infeasible";
  }
  return "unknown";
}

}  // namespace uap::core
