// Moment matching of ensemble mixtures (eq. 12-15) and the EU-only diagonal fit.
#include "uap_risk/calibration.hpp"

#include <stdexcept>

namespace uap::risk {

namespace {

double total_weight(std::span<const MixtureComponent> c) {
  double w = 0.0;
  for (const auto& x : c) w += x.weight;
  if (!(w > 0.0)) throw std::invalid_argument("moment matching: the component weights sum to " + std::to_string(w));
  return w;
}

core::Vec2 mixture_mean(std::span<const MixtureComponent> c, double w) {
  core::Vec2 mu = core::Vec2::Zero();
  for (const auto& x : c) mu += x.weight * x.mean;
  return mu / w;
}

/// The shape of every fit below: the mixture mean, and as covariance the sum over the components
/// of spread(x, mean), each component's weighted contribution, over the total weight.
template <class Spread>
core::Gaussian2 fit(std::span<const MixtureComponent> components, Spread spread) {
  const double w = total_weight(components);
  core::Gaussian2 g;
  g.mean = mixture_mean(components, w);
  core::Mat2 cov = core::Mat2::Zero();
  for (const auto& x : components) cov += spread(x, g.mean);
  g.cov = cov / w;
  return g;
}

}  // namespace

core::Gaussian2 moment_match(std::span<const MixtureComponent> components) {
  // E[x x^T] - mu mu^T, accumulated around the mean so nearly equal members lose no digits.
  return fit(components, [](const MixtureComponent& x, const core::Vec2& mean) -> core::Mat2 {
    const core::Vec2 d = x.mean - mean;
    return x.weight * (x.cov + d * d.transpose());
  });
}

core::Gaussian2 calibrated_sau(std::span<const MixtureComponent> components) {
  return fit(components, [](const MixtureComponent& x, const core::Vec2&) -> core::Mat2 { return x.weight * x.cov; });
}

core::Gaussian2 eu_only_fit(std::span<const MixtureComponent> components) {
  // The spread of the means alone, per axis (correlation 0).
  return fit(components, [](const MixtureComponent& x, const core::Vec2& mean) -> core::Mat2 {
    const core::Vec2 d = x.mean - mean;
    return core::Vec2(x.weight * d.x() * d.x(), x.weight * d.y() * d.y()).asDiagonal();
  });
}

}  // namespace uap::risk
