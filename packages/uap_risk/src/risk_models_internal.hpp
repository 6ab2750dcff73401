// Internal: what the translation units of the risk models (risk_models_*.cpp) share: the prepared
// records of a PredictionSet (UncertaintyRiskModel::Prepared), the per-candidate ego records and
// scratch buffers (UncertaintyRiskModel::Workspace), the component reductions and the ego steps.
#pragma once

#include "uap_risk/risk_models.hpp"

#include <algorithm>
#include <cstddef>
#include <vector>

namespace uap::risk::detail {

/// An axis-aligned box (tail boxes, their union per obstacle step, the ego's bounding box).
struct Box {
  double minx = 0.0;
  double maxx = 0.0;
  double miny = 0.0;
  double maxy = 0.0;
  [[nodiscard]] bool overlaps(const Box& o) const {
    return minx <= o.maxx && o.minx <= maxx && miny <= o.maxy && o.miny <= maxy;
  }
  void expand(const Box& o) {
    minx = std::min(minx, o.minx);
    maxx = std::max(maxx, o.maxx);
    miny = std::min(miny, o.miny);
    maxy = std::max(maxy, o.maxy);
  }
};

/// One component of one obstacle at one prediction step, ready for the hot path.
struct PreparedGaussian {
  ObstacleGaussian g;  // centre mean, front offset, covariance
  Box tail;            // the three centres +- tail_sigma sigma
  double harm_yaw = 0.0;
  double harm_cos = 1.0;  // cos / sin of harm_yaw
  double harm_sin = 0.0;
  double speed = 0.0;
};

/// One obstacle as the hot path needs it: type, size, mass, and its offsets into Prepared's arrays.
struct PreparedObstacle {
  int id = -1;
  core::ObstacleType type = core::ObstacleType::car;
  double length = 0.0;
  double width = 0.0;
  double mass = 0.0;
  double radius = 0.0;
  bool unit_harm = false;
  int members = 0;
  int modes = 0;
  int steps = 0;
  std::size_t gaussians = 0;  // offset: gaussians[gaussians + t * C + c]
  std::size_t weights = 0;    // offset: weights[weights + c]
  std::size_t boxes = 0;      // offset: step_boxes[boxes + t]
  [[nodiscard]] int components() const { return members * modes; }
};

/// A mean pose of a check component: centre and heading (cos, sin).
struct CheckPose {
  double x, y, c, s;
};

/// One obstacle's components for Algorithm 2's check.
struct CheckObstacle {
  int id = -1;
  double half_length = 0.0;
  double half_width = 0.0;
  double radius = 0.0;
  int members = 0;
  int modes = 0;
  int steps = 0;
  std::vector<double> weights;
  std::vector<CheckPose> poses;  // [c * steps + t]
};

/// The ego state matched to one prediction step (ego_steps); invalid outside the trajectory.
struct EgoStep {
  bool valid = false;
  EgoBox box;
  Box aabb;
  double v = 0.0;
  double yaw = 0.0;
};

/// A step of one component that total() may have to integrate: B * H (B >= P), H and the step.
struct BoundedStep {
  double bound;  // B * H >= P * H
  double harm;
  int step;
};

/// g_epi(g_ale(r_m,1..K) for m) over members x modes risks r; per_member optional (size M).
double aggregate(const double* r, const double* w, int M, int K, Aleatoric a, Epistemic e, double* per_member);

/// Fills the per-step ego records: prediction step t (time t0 + (t+1) dt) meets the ego state
/// nearest in time; steps outside the trajectory are marked invalid (no risk, no collision).
void ego_steps(const core::Trajectory& traj, const core::VehicleParameters& ego, double t0, double dt, int steps,
               std::vector<EgoStep>& out);

}  // namespace uap::risk::detail

namespace uap::risk {

struct UncertaintyRiskModel::Prepared {
  core::VehicleParameters ego;
  double t0 = 0.0;
  double dt = 0.1;
  int max_steps = 0;
  int max_components = 0;
  std::vector<detail::PreparedObstacle> obstacles;
  std::vector<detail::PreparedGaussian> gaussians;
  std::vector<double> weights;
  std::vector<detail::Box> step_boxes;
  std::vector<detail::CheckObstacle> checks;
  std::vector<double> snapshot;  // visit_numbers of the set it was prepared from
};

struct UncertaintyRiskModel::Workspace {
  std::vector<detail::EgoStep> ego;
  std::vector<double> acc;
  std::vector<double> step_risk;
  std::vector<detail::BoundedStep> pending;  // [c * steps + i]: component c's steps with a non-zero bound
  std::vector<int> pending_count;            // [c]
  int pending_stride = 0;
  std::vector<double> bound_z;    // per step: the bound arguments of every live component (3 each)
  std::vector<double> bound_phi;  // their Phi
  std::vector<int> bound_comp;    // per live component: its index
  std::vector<double> harm_x;     // per live component: the two logistic arguments of its harm
  std::vector<double> harm_p;     // and the injury probabilities
  void reserve(int steps, int components) {
    if (bound_comp.size() < static_cast<std::size_t>(components)) {
      harm_x.resize(2 * static_cast<std::size_t>(components));
      harm_p.resize(2 * static_cast<std::size_t>(components));
      bound_comp.resize(static_cast<std::size_t>(components));
      bound_z.resize(3 * static_cast<std::size_t>(components));
      bound_phi.resize(3 * static_cast<std::size_t>(components));
    }
    if (ego.size() < static_cast<std::size_t>(steps)) ego.resize(static_cast<std::size_t>(steps));
    if (acc.size() < static_cast<std::size_t>(components)) {
      acc.resize(static_cast<std::size_t>(components));
      step_risk.resize(static_cast<std::size_t>(components));
      pending_count.resize(static_cast<std::size_t>(components));
    }
    if (pending.size() < static_cast<std::size_t>(steps) * static_cast<std::size_t>(components) ||
        pending_stride < steps) {
      pending_stride = std::max(pending_stride, steps);
      pending.resize(static_cast<std::size_t>(pending_stride) * pending_count.size());
    }
  }
};

}  // namespace uap::risk
