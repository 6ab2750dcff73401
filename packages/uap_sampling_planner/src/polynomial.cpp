// Closed-form coefficients of the boundary-value quartic and quintic.
#include "uap_sampling_planner/polynomial.hpp"

#include <stdexcept>
#include <string>

namespace uap::planning {

namespace {
void require_duration(double T, const char* what) {
  if (!(T > 0.0)) throw std::invalid_argument(std::string(what) + ": duration must be > 0, got " + std::to_string(T));
}
}  // namespace

Polynomial5 quintic(double x0, double v0, double a0, double x1, double v1, double a1, double T) {
  require_duration(T, "quintic");
  // Residuals of the end conditions left after the start terms c0 + c1 t + c2 t^2.
  const double h = x1 - x0 - v0 * T - 0.5 * a0 * T * T;
  const double dv = v1 - v0 - a0 * T;
  const double da = a1 - a0;
  const double T2 = T * T, T3 = T2 * T;
  Polynomial5 p;
  p.c = {x0, v0, 0.5 * a0, (10.0 * h - 4.0 * dv * T + 0.5 * da * T2) / T3,
         (-15.0 * h + 7.0 * dv * T - da * T2) / (T3 * T), (6.0 * h - 3.0 * dv * T + 0.5 * da * T2) / (T3 * T2)};
  return p;
}

Polynomial5 quartic(double x0, double v0, double a0, double v1, double a1, double T) {
  require_duration(T, "quartic");
  const double dv = v1 - v0 - a0 * T;
  const double da = a1 - a0;
  Polynomial5 p;
  p.c = {x0, v0, 0.5 * a0, (3.0 * dv - da * T) / (3.0 * T * T), (da * T - 2.0 * dv) / (4.0 * T * T * T), 0.0};
  return p;
}

}  // namespace uap::planning
