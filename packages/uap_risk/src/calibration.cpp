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

}  // namespace

core::Gaussian2 moment_match(std::span<const MixtureComponent> components) {
  const double w = total_weight(components);
  core::Gaussian2 g;
  g.mean = mixture_mean(components, w);
  // E[x x^T] - mu mu^T, accumulated around the mean so nearly equal members lose no digits.
  core::Mat2 cov = core::Mat2::Zero();
  for (const auto& x : components) {
    const core::Vec2 d = x.mean - g.mean;
    cov += x.weight * (x.cov + d * d.transpose());
  }
  g.cov = cov / w;
  return g;
}

core::Gaussian2 calibrated_sau(std::span<const MixtureComponent> components) {
  const double w = total_weight(components);
  core::Gaussian2 g;
  g.mean = mixture_mean(components, w);
  core::Mat2 cov = core::Mat2::Zero();
  for (const auto& x : components) cov += x.weight * x.cov;
  g.cov = cov / w;
  return g;
}

core::Gaussian2 eu_only_fit(std::span<const MixtureComponent> components) {
  const double w = total_weight(components);
  core::Gaussian2 g;
  g.mean = mixture_mean(components, w);
  double vx = 0.0;
  double vy = 0.0;
  for (const auto& x : components) {
    const core::Vec2 d = x.mean - g.mean;
    vx += x.weight * d.x() * d.x();
    vy += x.weight * d.y() * d.y();
  }
  g.cov << vx / w, 0.0, 0.0, vy / w;
  return g;
}

}  // namespace uap::risk
