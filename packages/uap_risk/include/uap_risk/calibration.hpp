// Calibrated unimodal distributions of an ensemble (paper eq. 12-15) and the EU-only fit: each
// turns the M members (x K modes) of one obstacle at one step into a single Gaussian.
#pragma once

#include "uap_core/prediction.hpp"

#include <span>

namespace uap::risk {

/// One Gaussian of a mixture with its weight (for an ensemble of M unimodal members: 1/M).
struct MixtureComponent {
  double weight = 0.0;
  core::Vec2 mean = core::Vec2::Zero();
  core::Mat2 cov = core::Mat2::Zero();
};

/// Moment matching (eq. 12-14): the mean and covariance of the mixture, total uncertainty
/// (aleatoric spread of the members plus the epistemic spread of their means). Weights must be
/// non-negative and sum to a positive number; they are normalised.
[[nodiscard]] core::Gaussian2 moment_match(std::span<const MixtureComponent> components);

/// Calibrated SAU (eq. 12 and 15): the mixture mean with the weighted average of the covariances.
[[nodiscard]] core::Gaussian2 calibrated_sau(std::span<const MixtureComponent> components);

/// EU only: a Gaussian fitted to the component means alone, correlation 0 (diagonal covariance,
/// the weighted population variances of x and y).
[[nodiscard]] core::Gaussian2 eu_only_fit(std::span<const MixtureComponent> components);

}  // namespace uap::risk
