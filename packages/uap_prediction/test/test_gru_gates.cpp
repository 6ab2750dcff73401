// The fused GRU gates against the equations in double precision, over the range the gates see and
// beyond (saturation), on rows longer than one vector and with a remainder.
#include "gru_gates.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace uap::prediction {
namespace {

double sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }

TEST(GruGates, EqualTheGruEquationsToFloatRounding) {
  const std::int64_t h = 37, rows = 300;  // 37: four AVX2 vectors and a remainder
  std::vector<float> gh(rows * 3 * h), gi(rows * 3 * h), bn(h), hp(rows * h), hn(rows * h);
  auto value = [](std::int64_t i, double span) { return static_cast<float>(span * std::sin(0.37 * static_cast<double>(i) + 0.1)); };
  for (std::size_t i = 0; i < gh.size(); ++i) {
    gh[i] = value(static_cast<std::int64_t>(i), 6.0);
    gi[i] = value(static_cast<std::int64_t>(i) * 7 + 3, i % 97 == 0 ? 120.0 : 6.0);  // some saturate
  }
  for (std::int64_t j = 0; j < h; ++j) bn[j] = value(j + 11, 0.5);
  for (std::size_t i = 0; i < hp.size(); ++i) hp[i] = value(static_cast<std::int64_t>(i) * 5 + 1, 1.0);
  gru_gates(gh.data(), 3 * h, gi.data(), 3 * h, bn.data(), hp.data(), hn.data(), rows, h);
  double worst = 0.0;
  for (std::int64_t i = 0; i < rows; ++i) {
    for (std::int64_t j = 0; j < h; ++j) {
      const float* a = gh.data() + i * 3 * h;
      const float* x = gi.data() + i * 3 * h;
      const double r = sigmoid(double{x[j]} + a[j]), z = sigmoid(double{x[h + j]} + a[h + j]);
      const double n = std::tanh(double{x[2 * h + j]} + r * (double{a[2 * h + j]} + bn[j]));
      const double want = (1.0 - z) * n + z * hp[i * h + j];
      worst = std::max(worst, std::abs(want - hn[i * h + j]));
    }
  }
  EXPECT_LT(worst, 1e-6);
}

}  // namespace
}  // namespace uap::prediction
