// Internal: the elementwise half of a GRU step (the gates) in one pass over the rows, vectorised
// for AVX2 + FMA where the CPU has it (a generic clone otherwise). No LibTorch here.
#pragma once

#include <cstdint>

namespace uap::prediction {

/// For `rows` rows of hidden size `h`: gh = W_hh h_prev (row stride gh_stride; r | z | n thirds),
/// gi = the input projection with the biases b_ih + (b_hr, b_hz, 0) (row stride gi_stride), b_hn
/// (h floats), h_prev, h_next (row stride h):
///   r = sigmoid(gi_r + gh_r), z = sigmoid(gi_z + gh_z), n = tanh(gi_n + r (gh_n + b_hn)),
///   h_next = (1 - z) n + z h_prev   (torch's GRU equations).
/// sigmoid and tanh are evaluated through a Cephes-style exp (and tanh's polynomial near 0), a few
/// ulp from LibTorch's (Sleef) values.
void gru_gates(const float* gh, std::int64_t gh_stride, const float* gi, std::int64_t gi_stride, const float* b_hn,
               const float* h_prev, float* h_next, std::int64_t rows, std::int64_t h);

}  // namespace uap::prediction
