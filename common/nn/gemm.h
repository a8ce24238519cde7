// Matrix products with explicit, coarse threading: C (+)= A · B split into row (or column) blocks
// across OpenMP threads, each block a single-threaded Eigen GEMM.
//
// Why not Eigen's own threading: it synchronises its threads by spinning at every panel of the
// product, and starts threads for products as small as 50k multiply-adds. On a machine shared with
// other processes (actors, other learners, a build), one descheduled thread then stalls the other
// at every panel, and the many small products of a step (LSTM, heads, Act) each pay for a thread
// hand-off. Here a product only goes parallel above kParallelWork multiply-adds, threads meet once
// at the end, and everything else runs on the calling thread. The first use turns Eigen's internal
// threading off for the process (Eigen::setNbThreads(1)); common/nn does all threading itself.
// Inside an existing parallel region (a conv chunk, say) products always run single-threaded.
// Every product names its precision (GemmMode, common/nn/gemm_mode.h): in a bf16 mode a float
// product goes to GemmBf16 (common/nn/bf16_gemm.h) instead, which splits the same way; a and b
// are then maps or transposed maps, c a map. A double product is always fp64 (the gradient
// checks' networks).
#pragma once

#include <omp.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <type_traits>

#include "common/nn/bf16_gemm.h"
#include "common/nn/gemm_mode.h"

namespace qs::nn {

// Below this many multiply-adds a product runs on the calling thread (~0.1 ms of work).
inline constexpr double kParallelWork = 4.0e6;

// Turns Eigen's internal GEMM threading off, once per process.
void UseExplicitThreading();

// The threading of every product, fp32 or bf16: C [m, n] = A [m, k] · B [k, n] runs on the
// calling thread (whole()) when serial, inside a parallel region or below kParallelWork
// multiply-adds; otherwise the longer side of C is split in blocks that are multiples of 16
// (whole AVX-512 vectors), one per OpenMP thread: part(by_rows, lo, hi) for rows or columns
// [lo, hi) of C.
template <typename Whole, typename Part>
void SplitProduct(int64_t m, int64_t n, int64_t k, bool serial, Whole&& whole, Part&& part) {
  const double work = static_cast<double>(m) * n * k;
  const int max_threads = serial || omp_in_parallel() ? 1 : omp_get_max_threads();
  const int threads = static_cast<int>(std::min<double>(max_threads, std::max(1.0, work / kParallelWork)));
  if (threads <= 1) {
    whole();
    return;
  }
  const bool by_rows = m >= n;
  const int64_t len = by_rows ? m : n;
  const int64_t block = ((len + threads - 1) / threads + 15) / 16 * 16;
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int t = 0; t < threads; ++t) {
    const int64_t lo = std::min(len, t * block), hi = std::min(len, lo + block);
    if (hi > lo) part(by_rows, lo, hi);
  }
}

namespace gemm_detail {

template <typename M, int Options, typename S>
MatRef RefOf(const Eigen::Map<M, Options, S>& m) {
  return {m.data(), m.rows(), m.cols(), m.rowStride(), m.colStride()};
}
template <typename X>
MatRef RefOf(const Eigen::Transpose<X>& t) {
  const MatRef r = RefOf(t.nestedExpression());
  return {r.data, r.cols, r.rows, r.col_stride, r.row_stride};
}
template <typename M, int Options, typename S>
OutRef OutOf(Eigen::Map<M, Options, S>& m) {
  static_assert(std::decay_t<M>::IsRowMajor, "bf16 GEMM outputs are row-major maps");
  return {m.data(), m.rows(), m.cols(), m.outerStride()};
}

// True when the product was done in bf16 (a float product in a bf16 mode).
template <typename C, typename A, typename B>
bool TryBf16(C& c, const A& a, const B& b, bool accumulate, bool serial, const GemmMode& mode) {
  if constexpr (std::is_same_v<typename std::decay_t<C>::Scalar, float>) {
    if (mode.bf16) {
      GemmBf16(OutOf(c), RefOf(a), RefOf(b), accumulate, serial, mode.params);
      return true;
    }
  }
  return false;
}

}  // namespace gemm_detail

// On the calling thread whatever the size: for products inside a sequential loop (the LSTM's
// per-step recurrence), where a thread hand-off per step would cost more than it saves on a
// loaded machine.
template <typename C, typename A, typename B>
void GemmSerial(C&& c, const A& a, const B& b, bool accumulate, const GemmMode& mode) {
  if (gemm_detail::TryBf16(c, a, b, accumulate, true, mode)) return;
  UseExplicitThreading();
  if (accumulate) c.noalias() += a * b;
  else c.noalias() = a * b;
}

// c = a · b, or c += a · b when accumulate. a, b may be Eigen maps, transposes or blocks;
// c a writable map or block. mode: fp32 or bf16 (ignored for double).
template <typename C, typename A, typename B>
void Gemm(C&& c, const A& a, const B& b, bool accumulate, const GemmMode& mode) {
  if (gemm_detail::TryBf16(c, a, b, accumulate, false, mode)) return;
  UseExplicitThreading();
  auto run = [&](auto&& cc, const auto& aa, const auto& bb) {
    if (accumulate) cc.noalias() += aa * bb;
    else cc.noalias() = aa * bb;
  };
  SplitProduct(
      c.rows(), c.cols(), a.cols(), false, [&] { run(c, a, b); },
      [&](bool by_rows, int64_t lo, int64_t hi) {
        if (by_rows) run(c.middleRows(lo, hi - lo), a.middleRows(lo, hi - lo), b);
        else run(c.middleCols(lo, hi - lo), a, b.middleCols(lo, hi - lo));
      });
}

}  // namespace qs::nn
