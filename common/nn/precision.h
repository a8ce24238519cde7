// The arithmetic of the network's matrix products (network.precision; docs/network.md, "Precision").
//
// fp32: Eigen, the reference. bf16: the operands of every GEMM (convolutions as im2col, the FC
// layers, the LSTM, the heads; forward and backward) rounded to bfloat16, the products summed in
// fp32 (common/nn/bf16_gemm.h). Everything else stays fp32: parameters, gradients and their
// accumulation, Adam, the loss, GAE, checkpoints and the weights on the wire.
#pragma once

#include <string>
#include <string_view>

namespace qs::nn {

enum class Precision { kFp32, kBf16 };

// In bf16 precision: the parts of the network whose products take bf16 operands
// (network.bf16_parts; every part by default). A part switched off runs its products in fp32,
// the rest stays bf16: how the cost of bf16 to learning is traced to a part (docs/network.md,
// "Precision"). fp32 precision ignores it.
struct Bf16Parts {
  bool encoders = true;          // the three CNNs with their FC layers, and the action embedding
  bool lstm_input = true;        // the LSTMs' input projection x·W_ihᵀ and its gradient into x
  bool lstm_recurrent = true;    // the LSTMs' per-step h·W_hhᵀ, forward and backward
  bool actor_head = true;        // the policy head
  bool critic = true;            // the value head and the critic's own LSTM (critic_lstm)
  bool weight_gradients = true;  // every dW = dYᵀ·X, in the parts that are on
};

// "fp32" | "bf16"; ConfigError naming `field` otherwise.
Precision ParsePrecision(std::string_view field, std::string_view value);
const char* PrecisionName(Precision p);

// Whether this CPU and OS run AVX512_BF16 (cpuid leaf 7 subleaf 1, with AVX512F and the ZMM state
// enabled in XCR0). The environment variable QS_NO_BF16 set to anything but "" or "0" forces the
// answer to false: how the tests exercise the fallback on a CPU that has the instructions.
bool CpuHasBf16();

// The precision a network configured with `requested` runs: bf16 only where CpuHasBf16(), fp32
// otherwise, with one warning per process saying so (never an illegal instruction).
Precision RunnablePrecision(Precision requested);

}  // namespace qs::nn
