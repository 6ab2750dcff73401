// The batched Plackett sums of plackett_kernel.hpp: AVX2/FMA where the CPU has it, scalar otherwise.
#include "plackett_kernel.hpp"

#include <algorithm>
#include <cmath>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define UAP_RISK_HAVE_AVX2_KERNEL 1
#endif

namespace uap::risk::detail {

namespace {

// Hart's algorithm 5666 in West's (2005) form: Phi(-|x|) = exp(-x^2/2) A(|x|) / B(|x|) below
// 7.0710678 and exp(-x^2/2) / (sqrt(2 pi) CF(|x|)) above (continued fraction), 0 beyond 37.
constexpr double kHartA[7] = {0.0352624965998911, 0.700383064443688, 6.37396220353165, 33.912866078383,
                              112.079291497871,   221.213596169931,  220.206867912376};
constexpr double kHartB[8] = {0.0883883476483184, 1.75566716318264, 16.064177579207,  86.7807322029461,
                              296.564248779674,   637.333633378831, 793.826512519948, 440.413735824752};
// The continued fraction x + 1/(x + 2/(x + 3/(x + 4/(x + 0.65)))) as one ratio N(x) / D(x).
constexpr double kTailN[6] = {1.0, 0.65, 10.0, 3.9, 15.0, 1.95};
constexpr double kTailD[5] = {1.0, 0.65, 9.0, 3.25, 8.0};
constexpr double kHartSwitch = 7.07106781186547;
constexpr double kSqrt2PiD = 2.506628274631;
constexpr double kHartClamp = 38.0;  // Phi(-38) underflows exp's range used here: exactly 0 / 1

}  // namespace

double normal_cdf_hart(double x) {
  const double xa = std::min(std::abs(x), kHartClamp);
  const double ex = -0.5 * xa * xa;
  const double e = ex < -708.0 ? 0.0 : std::exp(ex);  // as the vector kernel: no subnormals
  double c = 0.0;
  if (xa < kHartSwitch) {
    double a = kHartA[0];
    for (int i = 1; i < 7; ++i) a = a * xa + kHartA[i];
    double b = kHartB[0];
    for (int i = 1; i < 8; ++i) b = b * xa + kHartB[i];
    c = e * a / b;
  } else {
    double n = kTailN[0];
    for (int i = 1; i < 6; ++i) n = n * xa + kTailN[i];
    double d = kTailD[0];
    for (int i = 1; i < 5; ++i) d = d * xa + kTailD[i];
    c = e * d / (n * kSqrt2PiD);
  }
  if (std::isnan(x)) return x;
  return x > 0.0 ? 1.0 - c : c;
}

namespace {

void plackett_sums_scalar(const double* a, const double* b, const double* w, int nodes, const double* hk,
                          const double* hs, int n, double* out) {
  for (int q = 0; q < n; ++q) {
    double sum = 0.0;
    for (int i = 0; i < nodes; ++i) sum += w[i] * std::exp(a[i] * hk[q] - b[i] * hs[q]);
    out[q] = sum;
  }
}

#ifdef UAP_RISK_HAVE_AVX2_KERNEL

/// exp(x) of four doubles: x = n ln2 + r (Cody-Waite, |r| <= ln2 / 2), exp(r) by its Taylor
/// polynomial to r^13 (truncation < 2e-16 relative), times 2^n built in the exponent bits.
/// x < -708 gives 0 (the Plackett exponents are <= 0, so no overflow handling is needed above 0;
/// inputs are clamped to 0 from above all the same).
__attribute__((target("avx2,fma"))) inline __m256d exp4(__m256d x) {
  const __m256d lo = _mm256_set1_pd(-708.0);
  const __m256d dead = _mm256_cmp_pd(x, lo, _CMP_LT_OQ);
  x = _mm256_min_pd(_mm256_max_pd(x, lo), _mm256_setzero_pd());
  const __m256d n = _mm256_round_pd(_mm256_mul_pd(x, _mm256_set1_pd(1.4426950408889634)),
                                    _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  __m256d r = _mm256_fnmadd_pd(n, _mm256_set1_pd(6.93147180369123816490e-01), x);
  r = _mm256_fnmadd_pd(n, _mm256_set1_pd(1.90821492927058770002e-10), r);
  __m256d p = _mm256_set1_pd(1.0 / 6227020800.0);
  p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(1.0 / 479001600.0));
  p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(1.0 / 39916800.0));
  p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(1.0 / 3628800.0));
  p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(1.0 / 362880.0));
  p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(1.0 / 40320.0));
  p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(1.0 / 5040.0));
  p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(1.0 / 720.0));
  p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(1.0 / 120.0));
  p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(1.0 / 24.0));
  p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(1.0 / 6.0));
  p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(0.5));
  p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(1.0));
  p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(1.0));
  // 2^n for n in [-1022, 0]: (n + 1023) << 52.
  const __m256i ni = _mm256_cvtepi32_epi64(_mm256_cvtpd_epi32(n));
  const __m256i bits = _mm256_slli_epi64(_mm256_add_epi64(ni, _mm256_set1_epi64x(1023)), 52);
  const __m256d y = _mm256_mul_pd(p, _mm256_castsi256_pd(bits));
  return _mm256_andnot_pd(dead, y);
}

/// The sums of 4 * B corners: B independent accumulators so the exponentials of different vectors
/// overlap in the pipeline.
template <int B>
__attribute__((target("avx2,fma"))) inline void plackett_blocks(const double* a, const double* b, const double* w,
                                                                int nodes, const double* hk, const double* hs,
                                                                double* res) {
  __m256d acc[B];
  __m256d vhk[B];
  __m256d vhs[B];
  for (int j = 0; j < B; ++j) {
    acc[j] = _mm256_setzero_pd();
    vhk[j] = _mm256_loadu_pd(hk + 4 * j);
    vhs[j] = _mm256_loadu_pd(hs + 4 * j);
  }
  for (int i = 0; i < nodes; ++i) {
    const __m256d ai = _mm256_set1_pd(a[i]);
    const __m256d bi = _mm256_set1_pd(b[i]);
    const __m256d wi = _mm256_set1_pd(w[i]);
    for (int j = 0; j < B; ++j) {
      acc[j] = _mm256_fmadd_pd(wi, exp4(_mm256_fmsub_pd(ai, vhk[j], _mm256_mul_pd(bi, vhs[j]))), acc[j]);
    }
  }
  for (int j = 0; j < B; ++j) _mm256_storeu_pd(res + 4 * j, acc[j]);
}

__attribute__((target("avx2,fma"))) void plackett_sums_avx2(const double* a, const double* b, const double* w,
                                                            int nodes, const double* hk, const double* hs, int n,
                                                            double* out) {
  alignas(32) double res[kMaxCorners];
  switch ((n + 3) / 4) {
    case 0: return;
    case 1: plackett_blocks<1>(a, b, w, nodes, hk, hs, res); break;
    case 2: plackett_blocks<2>(a, b, w, nodes, hk, hs, res); break;
    default: plackett_blocks<3>(a, b, w, nodes, hk, hs, res); break;
  }
  for (int q = 0; q < n; ++q) out[q] = res[q];
}

/// Phi(-xa) for xa >= 0 (clamped to kHartClamp) with e = exp(-xa^2 / 2) given.
__attribute__((target("avx2,fma"))) inline __m256d lower_tail4(__m256d xa, __m256d e) {
  __m256d a = _mm256_set1_pd(kHartA[0]);
  for (int i = 1; i < 7; ++i) a = _mm256_fmadd_pd(a, xa, _mm256_set1_pd(kHartA[i]));
  __m256d b = _mm256_set1_pd(kHartB[0]);
  for (int i = 1; i < 8; ++i) b = _mm256_fmadd_pd(b, xa, _mm256_set1_pd(kHartB[i]));
  const __m256d far = _mm256_cmp_pd(xa, _mm256_set1_pd(kHartSwitch), _CMP_GE_OQ);
  if (_mm256_movemask_pd(far) != 0) {
    // Beyond the switch: e D / (sqrt(2 pi) N), blended in before the one division.
    __m256d tn = _mm256_set1_pd(kTailN[0]);
    for (int i = 1; i < 6; ++i) tn = _mm256_fmadd_pd(tn, xa, _mm256_set1_pd(kTailN[i]));
    __m256d td = _mm256_set1_pd(kTailD[0]);
    for (int i = 1; i < 5; ++i) td = _mm256_fmadd_pd(td, xa, _mm256_set1_pd(kTailD[i]));
    a = _mm256_blendv_pd(a, td, far);
    b = _mm256_blendv_pd(b, _mm256_mul_pd(tn, _mm256_set1_pd(kSqrt2PiD)), far);
  }
  return _mm256_div_pd(_mm256_mul_pd(e, a), b);
}

__attribute__((target("avx2,fma"))) inline __m256d normal_cdf4(__m256d v) {
  const __m256d sign = _mm256_set1_pd(-0.0);
  const __m256d xa = _mm256_min_pd(_mm256_andnot_pd(sign, v), _mm256_set1_pd(kHartClamp));
  const __m256d e = exp4(_mm256_mul_pd(_mm256_set1_pd(-0.5), _mm256_mul_pd(xa, xa)));
  const __m256d c = lower_tail4(xa, e);
  const __m256d pos = _mm256_cmp_pd(v, _mm256_setzero_pd(), _CMP_GT_OQ);
  return _mm256_blendv_pd(c, _mm256_sub_pd(_mm256_set1_pd(1.0), c), pos);
}

/// Phi(-sqrt(d2)) for d2 >= 0, and 1 for d2 < 0; the exponential does not wait for the root.
__attribute__((target("avx2,fma"))) inline __m256d tail_mass4(__m256d d2) {
  const __m256d clamp2 = _mm256_set1_pd(kHartClamp * kHartClamp);
  const __m256d inside = _mm256_cmp_pd(d2, _mm256_setzero_pd(), _CMP_LT_OQ);
  const __m256d q = _mm256_min_pd(_mm256_max_pd(d2, _mm256_setzero_pd()), clamp2);
  const __m256d e = exp4(_mm256_mul_pd(_mm256_set1_pd(-0.5), q));
  const __m256d c = lower_tail4(_mm256_sqrt_pd(q), e);
  return _mm256_blendv_pd(c, _mm256_set1_pd(1.0), inside);
}

__attribute__((target("avx2,fma"))) inline __m256d logistic4(__m256d v) {
  // exp4 takes arguments <= 0: for x >= 0, 1 / (1 + e^-x); for x < 0, e^x / (1 + e^x).
  const __m256d one = _mm256_set1_pd(1.0);
  const __m256d neg = _mm256_cmp_pd(v, _mm256_setzero_pd(), _CMP_LT_OQ);
  const __m256d e = exp4(_mm256_sub_pd(_mm256_setzero_pd(), _mm256_andnot_pd(_mm256_set1_pd(-0.0), v)));
  const __m256d inv = _mm256_div_pd(one, _mm256_add_pd(one, e));
  return _mm256_blendv_pd(inv, _mm256_mul_pd(e, inv), neg);
}

/// out[q] = Kernel(x[q]) for q < n (any n >= 0), four at a time; the last partial vector padded
/// with zeros.
template <__m256d (*Kernel)(__m256d)>
__attribute__((target("avx2,fma"))) void map4(const double* x, int n, double* out) {
  int q = 0;
  for (; q + 4 <= n; q += 4) _mm256_storeu_pd(out + q, Kernel(_mm256_loadu_pd(x + q)));
  if (q < n) {
    alignas(32) double in[4] = {0.0, 0.0, 0.0, 0.0};
    alignas(32) double res[4];
    for (int i = q; i < n; ++i) in[i - q] = x[i];
    _mm256_store_pd(res, Kernel(_mm256_load_pd(in)));
    for (int i = q; i < n; ++i) out[i] = res[i - q];
  }
}

bool has_avx2() {
  static const bool v = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  }();
  return v;
}

#endif

}  // namespace

void plackett_sums(const double* a, const double* b, const double* w, int nodes, const double* hk, const double* hs,
                   int n, double* out) {
#ifdef UAP_RISK_HAVE_AVX2_KERNEL
  if (has_avx2()) {
    plackett_sums_avx2(a, b, w, nodes, hk, hs, n, out);
    return;
  }
#endif
  plackett_sums_scalar(a, b, w, nodes, hk, hs, n, out);
}

void normal_cdf_batch(const double* x, int n, double* out) {
#ifdef UAP_RISK_HAVE_AVX2_KERNEL
  if (has_avx2()) {
    map4<normal_cdf4>(x, n, out);
    return;
  }
#endif
  for (int q = 0; q < n; ++q) out[q] = normal_cdf_hart(x[q]);
}

void tail_mass_batch(const double* d2, int n, double* out) {
#ifdef UAP_RISK_HAVE_AVX2_KERNEL
  if (has_avx2()) {
    map4<tail_mass4>(d2, n, out);
    return;
  }
#endif
  for (int q = 0; q < n; ++q) out[q] = d2[q] < 0.0 ? 1.0 : normal_cdf_hart(-std::sqrt(d2[q]));
}

void logistic_batch(const double* x, int n, double* out) {
#ifdef UAP_RISK_HAVE_AVX2_KERNEL
  if (has_avx2()) {
    map4<logistic4>(x, n, out);
    return;
  }
#endif
  for (int q = 0; q < n; ++q) out[q] = 1.0 / (1.0 + std::exp(-x[q]));
}

bool plackett_uses_avx2() {
#ifdef UAP_RISK_HAVE_AVX2_KERNEL
  return has_avx2();
#else
  return false;
#endif
}

}  // namespace uap::risk::detail
