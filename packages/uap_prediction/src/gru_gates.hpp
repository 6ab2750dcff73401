// Internal: the elementwise half of a GRU step (the gates) in one pass over the rows, vectorised
// for AVX2 + FMA where the CPU has it (a generic clone otherwise). No LibTorch here.
#pragma once

#include <cstdint>

namespace uap::prediction {

/// For `rows` rows of hidden size `h`: g = [a_r | a_z | gh_n] (row stride g_stride; the r and z
/// pre-activations with every bias, and W_hn h + b_hn), gi_n = W_in x + b_in (row stride
/// gi_stride), h_prev, h_next (row stride h):
///   r = sigmoid(a_r), z = sigmoid(a_z), n = tanh(gi_n + r gh_n), h_next = (1 - z) n + z h_prev.
/// sigmoid and tanh are evaluated through a Cephes-style exp (and tanh's polynomial near 0), a few
/// ulp from LibTorch's (Sleef) values.
void gru_gates(const float* g, std::int64_t g_stride, const float* gi_n, std::int64_t gi_stride, const float* h_prev,
               float* h_next, std::int64_t rows, std::int64_t h);

}  // namespace uap::prediction
