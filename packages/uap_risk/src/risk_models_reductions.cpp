// The component reductions of the risk models: g_ale over one member's modes (wR, mlR, maxR) and
// g_epi over the members (avgR, maxR) of per-component risks.
#include "risk_models_internal.hpp"

#include <algorithm>

namespace uap::risk::detail {

namespace {

double aggregate_member(const double* r, const double* w, int K, Aleatoric a) {
  switch (a) {
    case Aleatoric::wR: {
      double s = 0.0;
      for (int k = 0; k < K; ++k) s += w[k] * r[k];
      return s;
    }
    case Aleatoric::mlR: {
      int best = 0;
      for (int k = 1; k < K; ++k) {
        if (w[k] > w[best]) best = k;
      }
      return r[best];
    }
    case Aleatoric::maxR: {
      double s = 0.0;
      for (int k = 0; k < K; ++k) s = std::max(s, r[k]);
      return s;
    }
  }
  return 0.0;
}

}  // namespace

double aggregate(const double* r, const double* w, int M, int K, Aleatoric a, Epistemic e, double* per_member) {
  double out = 0.0;
  for (int m = 0; m < M; ++m) {
    const double v = aggregate_member(r + m * K, w + m * K, K, a);
    if (per_member) per_member[m] = v;
    out = e == Epistemic::avgR ? out + v / M : std::max(out, v);
  }
  return out;
}

}  // namespace uap::risk::detail
