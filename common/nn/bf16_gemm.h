// bf16 GEMMs: C (+)= A·B with A and B rounded to bfloat16 (round to nearest even) and every
// product summed in fp32, by oneDNN's matmul (its brgemm kernels for AVX512_BF16); docs/network.md,
// "Precision", says why oneDNN and what the error bounds are.
//
// Gemm() and GemmSerial() (common/nn/gemm.h) come here for a float product whose GemmMode
// (common/nn/gemm_mode.h) says bf16. A mode may name a bf16 copy of the parameters (PolicyNet
// keeps one, rounded once per change): an operand that lies inside the fp32 parameters is then
// read from the copy, not rounded again.
#pragma once

#include <cstdint>

#include "common/nn/gemm_mode.h"

namespace qs::nn {

// A strided fp32 matrix: element (i, j) at data[i * row_stride + j * col_stride], strides >= 0.
struct MatRef {
  const float* data;
  int64_t rows, cols, row_stride, col_stride;
};
// A row-major fp32 output: element (i, j) at data[i * ld + j].
struct OutRef {
  float* data;
  int64_t rows, cols, ld;
};

// c = a·b, or c += a·b when accumulate; a [m, k], b [k, n], c [m, n]. Splits across OpenMP threads
// as Gemm() does (above kParallelWork multiply-adds, outside parallel regions) unless serial.
// std::invalid_argument on mismatched shapes.
// params: the parameters' bf16 copy (GemmMode::params), or null to round every operand.
void GemmBf16(const OutRef& c, const MatRef& a, const MatRef& b, bool accumulate, bool serial,
              const Bf16Params* params);

// y[i] = x[i] rounded to bf16: nearest, ties to even; NaN stays a (quiet) NaN; fp32 subnormals
// become zero of the same sign, as the AVX512_BF16 conversion does. Vectorised where the CPU has
// AVX512_BF16, the same bits otherwise.
void RoundToBf16(const float* x, int64_t n, uint16_t* y);
inline float Bf16ToFloat(uint16_t v) {
  const uint32_t u = static_cast<uint32_t>(v) << 16;
  float f;
  __builtin_memcpy(&f, &u, sizeof f);
  return f;
}

// One bf16 value as stored (the upper half of an fp32), a distinct type so that reading it as a
// number always goes through Bf16ToFloat: bf16 precision keeps the convolutions' activations in it
// (PolicyNet), at half the memory, because their consumers round them to bf16 anyway.
struct Bf16 {
  uint16_t bits;
  explicit operator float() const { return Bf16ToFloat(bits); }
};
static_assert(sizeof(Bf16) == sizeof(uint16_t), "Bf16 arrays are rounded into as uint16_t arrays");

}  // namespace qs::nn
