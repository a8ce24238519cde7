#include "deploy/apps/bench/peak_loop.h"

#include <immintrin.h>

#include "common/nn/precision.h"
#include "deploy/apps/bench/report.h"

namespace qs::bench {
namespace {

// 12 chains: more than latency (4 cycles) x throughput (2 per cycle, or 1 on double-pumped cores)
// needs, few enough to stay in registers.
constexpr int kChains = 12;
constexpr int64_t kInner = 1 << 16;

__attribute__((target("avx512f"), noinline)) float FmaBlock(int64_t blocks) {
  __m512 acc[kChains];
  for (int j = 0; j < kChains; ++j) acc[j] = _mm512_set1_ps(0.001f * j);
  const __m512 a = _mm512_set1_ps(0.999999f), b = _mm512_set1_ps(1e-7f);
  for (int64_t i = 0; i < blocks * kInner; ++i)
    for (int j = 0; j < kChains; ++j) acc[j] = _mm512_fmadd_ps(a, acc[j], b);
  __m512 s = acc[0];
  for (int j = 1; j < kChains; ++j) s = _mm512_add_ps(s, acc[j]);
  return _mm512_reduce_add_ps(s);
}

__attribute__((target("avx512f,avx512bf16"), noinline)) float DotBlock(int64_t blocks) {
  __m512 acc[kChains];
  for (int j = 0; j < kChains; ++j) acc[j] = _mm512_set1_ps(0.001f * j);
  const __m512bh a = _mm512_cvtne2ps_pbh(_mm512_set1_ps(0.5f), _mm512_set1_ps(0.25f));
  const __m512bh b = _mm512_cvtne2ps_pbh(_mm512_set1_ps(1e-3f), _mm512_set1_ps(2e-3f));
  for (int64_t i = 0; i < blocks * kInner; ++i)
    for (int j = 0; j < kChains; ++j) acc[j] = _mm512_dpbf16_ps(acc[j], a, b);
  __m512 s = acc[0];
  for (int j = 1; j < kChains; ++j) s = _mm512_add_ps(s, acc[j]);
  return _mm512_reduce_add_ps(s);
}

// Runs block(n) with n doubling until one call takes a tenth of `seconds`, then for `seconds`.
template <typename Block>
double Rate(double seconds, double macs_per_iteration, Block block) {
  volatile float sink = 0;
  int64_t n = 1;
  for (;;) {
    const double t0 = NowSeconds();
    sink = sink + block(n);
    if (NowSeconds() - t0 > seconds / 10) break;
    n *= 2;
  }
  int64_t done = 0;
  const double t0 = NowSeconds();
  while (NowSeconds() - t0 < seconds) {
    sink = sink + block(n);
    done += n;
  }
  return static_cast<double>(done) * kInner * kChains * macs_per_iteration / (NowSeconds() - t0);
}

}  // namespace

double Fp32FmaPeak(double seconds) { return Rate(seconds, 16, FmaBlock); }

double Bf16DotPeak(double seconds) {
  if (!nn::CpuHasBf16()) return 0;
  return Rate(seconds, 32, DotBlock);
}

}  // namespace qs::bench
