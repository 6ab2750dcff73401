// The fused GRU gates (gru_gates.hpp): branch-free exp so that GCC vectorises the loop.
#include "gru_gates.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace uap::prediction {

namespace {

/// exp(x) for x in [-87, 87] (clamped): 2^n e^r with n = round(x / ln 2), |r| <= ln 2 / 2, e^r by a
/// degree-6 polynomial (Cephes expf's coefficients), 2^n by assembling the exponent bits.
/// Branch-free and without library calls, so that the loops below vectorise.
inline float fast_exp(float x) {
  x = x < -87.0F ? -87.0F : x;
  x = x > 87.0F ? 87.0F : x;
  constexpr float kRound = 12582912.0F;  // 1.5 * 2^23: adding and subtracting it rounds to an integer
  const float n = (x * 1.44269504088896341F + kRound) - kRound;
  float r = x - n * 0.693359375F;
  r = r + n * 2.12194440e-4F;
  float p = 1.9875691500E-4F;
  p = p * r + 1.3981999507E-3F;
  p = p * r + 8.3334519073E-3F;
  p = p * r + 4.1665795894E-2F;
  p = p * r + 1.6666665459E-1F;
  p = p * r + 5.0000001201E-1F;
  p = p * r * r + r + 1.0F;
  const std::int32_t bits = (static_cast<std::int32_t>(n) + 127) * (1 << 23);
  float scale;
  std::memcpy(&scale, &bits, sizeof scale);
  return p * scale;
}

inline float sigmoid(float x) { return 1.0F / (1.0F + fast_exp(-x)); }
/// tanh: Cephes tanhf's odd polynomial for |x| < 0.625 (where 1 - 2 / (1 + e^2x) would lose the
/// relative accuracy), the exp form beyond; both computed, one selected (no branch).
inline float tanh_of(float x) {
  const float z = x * x;
  float p = -5.70498872745E-3F;
  p = p * z + 2.06390887954E-2F;
  p = p * z - 5.37397155531E-2F;
  p = p * z + 1.33314422036E-1F;
  p = p * z - 3.33332819422E-1F;
  const float small = p * z * x + x;
  const float large = 1.0F - 2.0F / (1.0F + fast_exp(2.0F * x));
  return (x < 0.625F && x > -0.625F) ? small : large;
}

/// One row: h floats of each input.
inline void gates_row(const float* __restrict gh, const float* __restrict gi, const float* __restrict b_hn,
                      const float* __restrict hp, float* __restrict hn, std::int64_t h) {
  for (std::int64_t j = 0; j < h; ++j) {
    const float r = sigmoid(gi[j] + gh[j]), z = sigmoid(gi[h + j] + gh[h + j]);
    const float n = tanh_of(gi[2 * h + j] + r * (gh[2 * h + j] + b_hn[j]));
    hn[j] = n + z * (hp[j] - n);
  }
}

__attribute__((target("avx2,fma"))) void gates_row_avx2(const float* __restrict gh, const float* __restrict gi,
                                                          const float* __restrict b_hn, const float* __restrict hp,
                                                          float* __restrict hn, std::int64_t h) {
  gates_row(gh, gi, b_hn, hp, hn, h);
}

void gates_row_generic(const float* gh, const float* gi, const float* b_hn, const float* hp, float* hn, std::int64_t h) {
  gates_row(gh, gi, b_hn, hp, hn, h);
}

bool has_avx2_fma() {
  static const bool has = [] {
    __builtin_cpu_init();  // needed when the first call comes from a static initialiser
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  }();
  return has;
}

template <class Row>
void all_rows(Row row, const float* gh, std::int64_t gh_stride, const float* gi, std::int64_t gi_stride,
              const float* b_hn, const float* h_prev, float* h_next, std::int64_t rows, std::int64_t h) {
  for (std::int64_t i = 0; i < rows; ++i) row(gh + i * gh_stride, gi + i * gi_stride, b_hn, h_prev + i * h, h_next + i * h, h);
}

}  // namespace

void gru_gates(const float* gh, std::int64_t gh_stride, const float* gi, std::int64_t gi_stride, const float* b_hn,
               const float* h_prev, float* h_next, std::int64_t rows, std::int64_t h) {
  if (has_avx2_fma()) {
    all_rows(gates_row_avx2, gh, gh_stride, gi, gi_stride, b_hn, h_prev, h_next, rows, h);
  } else {
    all_rows(gates_row_generic, gh, gh_stride, gi, gi_stride, b_hn, h_prev, h_next, rows, h);
  }
}

}  // namespace uap::prediction
