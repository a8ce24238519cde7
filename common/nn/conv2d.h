// 2-D convolution without padding (NatureCNN's layers), as im2col + one GEMM per chunk of samples.
//
// Layout is channels-last (NHWC) throughout: an image is [H, W, C] row-major, so for one output
// pixel and one kernel row the K·C input values it reads are contiguous, im2col is a sequence of
// memcpy-like runs, and the GEMM output [pixels, OC] is already the next layer's NHWC input.
// Consequently the weight is [OC, K, K, IC] (kernel row, kernel column, input channel), not
// PyTorch's [OC, IC, K, K]; tests/reference/torch_policy.py permutes between the two.
//
// Work is split into chunks of whole samples whose im2col buffer (about kColChunkBytes) stays in
// cache; chunks run in parallel on OpenMP threads, each with its own scratch and, in the backward,
// its own weight-gradient accumulator that is summed in thread order afterwards (deterministic for
// a given thread count). A single chunk runs on the calling thread, its GEMM split by Gemm().
// The backward recomputes im2col from the input instead of keeping it from the forward: a few
// percent of the time, and it cuts the minibatch's activation memory by three quarters.
#pragma once

#include <cstdint>

#include "common/nn/gemm_mode.h"

namespace qs::nn {

struct Conv2dShape {
  int64_t in_h = 0, in_w = 0, in_c = 0;
  int64_t out_c = 0;
  int64_t kernel = 0;  // square kernel K x K
  int64_t stride = 1;
  int64_t out_h() const { return (in_h - kernel) / stride + 1; }
  int64_t out_w() const { return (in_w - kernel) / stride + 1; }
  int64_t patch() const { return kernel * kernel * in_c; }            // P: one im2col row
  int64_t in_size() const { return in_h * in_w * in_c; }              // one input sample
  int64_t out_size() const { return out_h() * out_w() * out_c; }      // one output sample
  int64_t weight_size() const { return out_c * patch(); }
};

// Sample i of the input is in + i * in_stride: [H, W, IC] values of type TIn (uint8_t observations,
// T activations, or Bf16 activations in bf16 precision), multiplied by in_scale when read (1/255
// turns uint8 into [0, 1]).
// w [OC, K, K, IC], b [OC] -> out [N, OH, OW, OC] (overwritten); a Bf16 out is the T result
// rounded to nearest even. The products in gemm.data.
template <typename T, typename TIn, typename TOut>
void Conv2dForward(const Conv2dShape& s, int64_t n, const TIn* in, int64_t in_stride, T in_scale, const T* w,
                   const T* b, TOut* out, const LayerGemm& gemm);

// dout [N, OH, OW, OC] -> dw [OC, K, K, IC] +=, db [OC] +=, and, unless din is null,
// din [N, H, W, IC] += (sample i at din + i * in_stride). in, in_stride and in_scale as in the forward.
// din's products in gemm.data, dw's in gemm.weight_grad.
template <typename T, typename TIn>
void Conv2dBackward(const Conv2dShape& s, int64_t n, const TIn* in, int64_t in_stride, T in_scale, const T* w,
                    const T* dout, T* dw, T* db, T* din, const LayerGemm& gemm);

}  // namespace qs::nn
