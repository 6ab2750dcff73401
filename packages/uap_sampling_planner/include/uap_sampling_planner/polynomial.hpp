// Quartic and quintic polynomials from boundary conditions: the longitudinal (velocity keeping)
// and lateral profiles of the Frenet lattice.
#pragma once

#include <array>

namespace uap::planning {

/// p(x) = c0 + c1 x + ... + c5 x^5 with value and three derivatives (allocation-free, value type).
struct Polynomial5 {
  std::array<double, 6> c{};  ///< coefficients, c[0] constant term (quartics have c[5] = 0)

  [[nodiscard]] double value(double x) const {
    return c[0] + x * (c[1] + x * (c[2] + x * (c[3] + x * (c[4] + x * c[5]))));
  }
  [[nodiscard]] double d1(double x) const {
    return c[1] + x * (2.0 * c[2] + x * (3.0 * c[3] + x * (4.0 * c[4] + x * 5.0 * c[5])));
  }
  [[nodiscard]] double d2(double x) const {
    return 2.0 * c[2] + x * (6.0 * c[3] + x * (12.0 * c[4] + x * 20.0 * c[5]));
  }
  [[nodiscard]] double d3(double x) const { return 6.0 * c[3] + x * (24.0 * c[4] + x * 60.0 * c[5]); }
};

/// Quintic with p(0) = x0, p'(0) = v0, p''(0) = a0, p(T) = x1, p'(T) = v1, p''(T) = a1.
/// Throws std::invalid_argument when T <= 0.
[[nodiscard]] Polynomial5 quintic(double x0, double v0, double a0, double x1, double v1, double a1, double T);

/// Quartic with p(0) = x0, p'(0) = v0, p''(0) = a0, p'(T) = v1, p''(T) = a1 (end position free).
/// Throws std::invalid_argument when T <= 0.
[[nodiscard]] Polynomial5 quartic(double x0, double v0, double a0, double v1, double a1, double T);

}  // namespace uap::planning
