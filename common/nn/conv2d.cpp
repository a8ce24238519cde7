#include "common/nn/conv2d.h"

#include <omp.h>

#include <algorithm>
#include <type_traits>
#include <vector>

#include "common/nn/bf16_gemm.h"
#include "common/nn/gemm.h"
#include "common/nn/tensor.h"

namespace qs::nn {
namespace {

// Target size of one chunk's im2col buffer: fits the 1 MB L2 of the machines we run on with room
// for the weights.
constexpr int64_t kColChunkBytes = 512 * 1024;

template <typename T>
int64_t SamplesPerChunk(const Conv2dShape& s) {
  const int64_t bytes_per_sample = s.out_h() * s.out_w() * s.patch() * static_cast<int64_t>(sizeof(T));
  return std::max<int64_t>(1, kColChunkBytes / bytes_per_sample);
}

// col [count, OH, OW, K, K, IC] from samples [first, first + count).
template <typename T, typename TIn>
void Im2Col(const Conv2dShape& s, int64_t first, int64_t count, const TIn* in, int64_t in_stride, T scale, T* col) {
  const int64_t oh = s.out_h(), ow = s.out_w(), run = s.kernel * s.in_c, P = s.patch();
  for (int64_t i = 0; i < count; ++i) {
    const TIn* img = in + (first + i) * in_stride;
    for (int64_t oy = 0; oy < oh; ++oy)
      for (int64_t ox = 0; ox < ow; ++ox) {
        T* dst = col + ((i * oh + oy) * ow + ox) * P;
        for (int64_t ky = 0; ky < s.kernel; ++ky) {
          const TIn* src = img + ((oy * s.stride + ky) * s.in_w + ox * s.stride) * s.in_c;
          for (int64_t j = 0; j < run; ++j) dst[ky * run + j] = static_cast<T>(src[j]) * scale;
        }
      }
  }
}

// din += col2im(dcol) for samples [first, first + count); dcol [count, OH, OW, K, K, IC].
template <typename T>
void Col2Im(const Conv2dShape& s, int64_t first, int64_t count, const T* dcol, T* din, int64_t in_stride) {
  const int64_t oh = s.out_h(), ow = s.out_w(), run = s.kernel * s.in_c, P = s.patch();
  for (int64_t i = 0; i < count; ++i) {
    T* img = din + (first + i) * in_stride;
    for (int64_t oy = 0; oy < oh; ++oy)
      for (int64_t ox = 0; ox < ow; ++ox) {
        const T* src = dcol + ((i * oh + oy) * ow + ox) * P;
        for (int64_t ky = 0; ky < s.kernel; ++ky) {
          T* dst = img + ((oy * s.stride + ky) * s.in_w + ox * s.stride) * s.in_c;
          for (int64_t j = 0; j < run; ++j) dst[j] += src[ky * run + j];
        }
      }
  }
}

// Runs body(chunk_index, thread_index) over all chunks: in parallel when there are several chunks
// and enough work (multiply-adds) to pay for waking a thread; otherwise on the calling thread,
// whose GEMMs Gemm() may then split.
template <typename Body>
int ForChunks(int64_t chunks, double work, Body&& body) {
  if (chunks <= 1 || work < 2 * kParallelWork || omp_in_parallel()) {
    for (int64_t c = 0; c < chunks; ++c) body(c, 0);
    return 1;
  }
  const int threads = static_cast<int>(std::min<int64_t>(omp_get_max_threads(), chunks));
#pragma omp parallel num_threads(threads)
  {
    const int tid = omp_get_thread_num();
#pragma omp for schedule(static)
    for (int64_t c = 0; c < chunks; ++c) body(c, tid);
  }
  return threads;
}

}  // namespace

template <typename T, typename TIn, typename TOut>
void Conv2dForward(const Conv2dShape& s, int64_t n, const TIn* in, int64_t in_stride, T in_scale, const T* w,
                   const T* b, TOut* out, const LayerGemm& gemm) {
  constexpr bool kRoundOut = std::is_same_v<TOut, Bf16>;
  static_assert(kRoundOut ? std::is_same_v<T, float> : std::is_same_v<TOut, T>, "out is T, or Bf16 for float");
  const int64_t spc = SamplesPerChunk<T>(s), chunks = (n + spc - 1) / spc;
  const int64_t pix = s.out_h() * s.out_w(), P = s.patch();
  const auto W = Mat(w, s.out_c, P);                 // [OC, P]
  const auto B = Row(b, s.out_c);                    // [OC]
  const double work = static_cast<double>(n) * pix * P * s.out_c;
  ForChunks(chunks, work, [&](int64_t c, int) {
    thread_local AlignedVector<T> col_buf, y_buf;
    const int64_t first = c * spc, count = std::min(spc, n - first), rows = count * pix;
    T* col = Reserve(col_buf, rows * P);             // [count * OH * OW, P]
    Im2Col(s, first, count, in, in_stride, in_scale, col);
    TOut* chunk_out = out + first * pix * s.out_c;
    T* y = nullptr;
    if constexpr (kRoundOut) {
      y = Reserve(y_buf, rows * s.out_c);           // the chunk in fp32, rounded into out below
    } else {
      y = chunk_out;
    }
    auto Y = Mat(y, rows, s.out_c);                  // [count * OH * OW, OC]
    Gemm(Y, Mat(static_cast<const T*>(col), rows, P), W.transpose(), false, gemm.data);
    Y.rowwise() += B;
    if constexpr (kRoundOut) RoundToBf16(y, rows * s.out_c, reinterpret_cast<uint16_t*>(chunk_out));
  });
}

template <typename T, typename TIn>
void Conv2dBackward(const Conv2dShape& s, int64_t n, const TIn* in, int64_t in_stride, T in_scale, const T* w,
                    const T* dout, T* dw, T* db, T* din, const LayerGemm& gemm) {
  const int64_t spc = SamplesPerChunk<T>(s), chunks = (n + spc - 1) / spc;
  const int64_t pix = s.out_h() * s.out_w(), P = s.patch(), OC = s.out_c;
  const auto W = Mat(w, OC, P);                      // [OC, P]
  const int max_threads = static_cast<int>(std::max<int64_t>(1, std::min<int64_t>(omp_get_max_threads(), chunks)));
  // Per-thread partial sums: dw [OC, P] then db [OC], for each thread.
  // Aligned: the bias sums below are vectorised from the destination's alignment, which would
  // otherwise decide their order and make two identical calls differ in the last bit.
  AlignedVector<T> partial(static_cast<size_t>(max_threads * (OC * P + OC)), T(0));
  const double work = static_cast<double>(n) * pix * P * OC * (din ? 2 : 1);
  const int used = ForChunks(chunks, work, [&](int64_t c, int tid) {
    thread_local AlignedVector<T> col_buf, dcol_buf;
    const int64_t first = c * spc, count = std::min(spc, n - first), rows = count * pix;
    T* col = Reserve(col_buf, rows * P);             // [count * OH * OW, P]
    Im2Col(s, first, count, in, in_stride, in_scale, col);
    const auto dY = Mat(dout + first * pix * OC, rows, OC);  // [count * OH * OW, OC]
    T* pdw = partial.data() + tid * (OC * P + OC);
    Gemm(Mat(pdw, OC, P), dY.transpose(), Mat(static_cast<const T*>(col), rows, P), true, gemm.weight_grad);
    Row(pdw + OC * P, OC) += dY.colwise().sum();
    if (din) {
      T* dcol = Reserve(dcol_buf, rows * P);         // [count * OH * OW, P]
      Gemm(Mat(dcol, rows, P), dY, W, false, gemm.data);
      Col2Im(s, first, count, static_cast<const T*>(dcol), din, in_stride);
    }
  });
  for (int t = 0; t < used; ++t) {
    const T* pdw = partial.data() + t * (OC * P + OC);
    Row(dw, OC * P) += Row(pdw, OC * P);
    Row(db, OC) += Row(pdw + OC * P, OC);
  }
}

#define QS_CONV2D_FORWARD(T, TIn, TOut) \
  template void Conv2dForward<T, TIn, TOut>(const Conv2dShape&, int64_t, const TIn*, int64_t, T, const T*, const T*, \
                                            TOut*, const LayerGemm&);
#define QS_CONV2D_BACKWARD(T, TIn)                                                                             \
  template void Conv2dBackward<T, TIn>(const Conv2dShape&, int64_t, const TIn*, int64_t, T, const T*, const T*, \
                                       T*, T*, T*, const LayerGemm&);
QS_CONV2D_FORWARD(float, float, float)
QS_CONV2D_FORWARD(float, uint8_t, float)
QS_CONV2D_FORWARD(double, double, double)
QS_CONV2D_FORWARD(double, uint8_t, double)
// bf16 precision's activations: conv1 and conv2 store Bf16, conv3 feeds the FC layer in fp32.
QS_CONV2D_FORWARD(float, uint8_t, Bf16)
QS_CONV2D_FORWARD(float, Bf16, Bf16)
QS_CONV2D_FORWARD(float, Bf16, float)
QS_CONV2D_BACKWARD(float, float)
QS_CONV2D_BACKWARD(float, uint8_t)
QS_CONV2D_BACKWARD(float, Bf16)
QS_CONV2D_BACKWARD(double, double)
QS_CONV2D_BACKWARD(double, uint8_t)
#undef QS_CONV2D_FORWARD
#undef QS_CONV2D_BACKWARD

}  // namespace qs::nn
