// The precision of a matrix product, passed explicitly to every product: a layer call is given
// the modes of its products (LayerGemm), each product names its mode (Gemm(..., mode)).
// PolicyNet decides them per part of the network (network.bf16_parts, docs/network.md,
// "Precision"); nothing is kept in thread-local or global state, so a parallel region needs no
// copying of a mode into its threads.
#pragma once

#include <cstdint>

namespace qs::nn {

// Parameters [size] in fp32 and their bf16 copy, element for element.
struct Bf16Params {
  const float* fp32 = nullptr;
  const uint16_t* bf16 = nullptr;
  int64_t size = 0;
};

// One product: fp32 (Eigen), or bf16 operands with fp32 sums (GemmBf16, common/nn/bf16_gemm.h).
// params, where given, names the bf16 copy of the parameters: an operand lying inside the fp32
// parameters is then read from the copy instead of being rounded again.
struct GemmMode {
  bool bf16 = false;
  const Bf16Params* params = nullptr;
};

// The products of one layer call: `data` for the forward and the gradient into the input
// (x·Wᵀ, dY·W), `recurrent` for an LSTM's per-step h·W_hhᵀ and its backward, `weight_grad` for
// the weight gradients dW = dYᵀ·X, which sum over every row of the minibatch.
struct LayerGemm {
  GemmMode data;
  GemmMode recurrent;
  GemmMode weight_grad;
};

// Every product fp32: what double networks, the references and fp32 precision use.
inline constexpr LayerGemm kFp32Gemm{};

}  // namespace qs::nn
