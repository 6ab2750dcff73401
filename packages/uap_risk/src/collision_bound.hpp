// Internal: collision_probability_bound() in two halves, so the risk hot path can evaluate the
// normal CDFs of many obstacle Gaussians of one ego step in one batch (the CDF kernel is latency
// bound on a single vector).
#pragma once

#include "uap_risk/collision_probability.hpp"

namespace uap::risk::detail {

/// Writes d_j^2 of the three obstacle Gaussians (rear, centre, front) to z[0..3) and returns how
/// many are inside the tail clip (0..3). d_j: the Mahalanobis distance of Gaussian j from the ego
/// footprint, floored by the axis distances; -1 for a mean inside the footprint (bound 1), 1e300
/// beyond the tail clip (bound 0). The bound is bound_from_masses(sum_j tail_mass(z_j)).
int bound_arguments(const EgoBox& ego, const ObstacleGaussian& gaussian, double sigma_floor_m, double tail_sigma,
                    double* z);

/// The bound from the sum of the live Gaussians' half-plane masses: Phi(-d) is the exact mass of a
/// half-plane containing the rectangle; the relative margin covers the rounding of both this and
/// the exact integral (and the approximation's relative error, < 3e-9 in the far tail).
inline double bound_from_masses(double sum_phi) { return sum_phi / 3.0 * (1.0 + 1e-7); }

}  // namespace uap::risk::detail
