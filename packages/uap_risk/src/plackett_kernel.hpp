// Internal kernels of the collision-probability hot path: the Gauss-Legendre sum of Plackett's
// integrand for up to 12 corners at once,
//   sum_i w_i exp(a_i hk_q - b_i hs_q)  for q < n,
// and the standard normal CDF of up to 12 arguments at once (Hart's rational approximation as
// given by West 2005, absolute error < 4e-16, relative error < 1e-8 in the lower tail), each with an AVX2/FMA kernel (4 values per vector,
// a polynomial exp accurate to ~1 ulp on [-708, 0]) chosen at run time and a scalar fallback for
// CPUs without AVX2.
#pragma once

namespace uap::risk::detail {

inline constexpr int kMaxCorners = 12;

/// out[q] = sum_{i < nodes} w[i] exp(a[i] hk[q] - b[i] hs[q]) for q < n (n <= kMaxCorners). hk and hs
/// hold kMaxCorners entries, those from n on padded with hk = 0, hs = 1e4; out holds n. An exponent
/// below -708 gives 0.
void plackett_sums(const double* a, const double* b, const double* w, int nodes, const double* hk,
                   const double* hs, int n, double* out);

/// out[q] = Phi(x[q]) for q < n (any n >= 0); x may be +-infinity.
void normal_cdf_batch(const double* x, int n, double* out);

/// out[q] = Phi(-sqrt(d2[q])) for d2[q] >= 0, and 1 where d2[q] < 0 (any n >= 0): the tail mass
/// beyond a standardised distance given squared (the exponential need not wait for the root).
void tail_mass_batch(const double* d2, int n, double* out);

/// out[q] = 1 / (1 + exp(-x[q])) (any n >= 0): the logistic injury models in batches.
void logistic_batch(const double* x, int n, double* out);

/// Phi(x) by the same approximation, one value (the scalar form of normal_cdf_batch).
[[nodiscard]] double normal_cdf_hart(double x);

/// True when the AVX2 kernel is in use (for the benchmark's report).
[[nodiscard]] bool plackett_uses_avx2();

}  // namespace uap::risk::detail
