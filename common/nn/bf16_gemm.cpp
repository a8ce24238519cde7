#include "common/nn/bf16_gemm.h"

#include <immintrin.h>
#include <omp.h>

#include <algorithm>
#include <cstring>
#include <oneapi/dnnl/dnnl.hpp>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "common/nn/gemm.h"
#include "common/nn/precision.h"
#include "common/nn/tensor.h"

namespace qs::nn {

namespace {

uint16_t RoundOne(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  if ((u & 0x7fffffffu) > 0x7f800000u) return static_cast<uint16_t>((u >> 16) | 0x40u);  // quiet NaN
  if ((u & 0x7f800000u) == 0) return static_cast<uint16_t>((u >> 16) & 0x8000u);        // 0, subnormal
  u += 0x7fffu + ((u >> 16) & 1u);
  return static_cast<uint16_t>(u >> 16);
}

__attribute__((target("avx512f,avx512bf16"))) int64_t RoundAvx512Bf16(const float* x, int64_t n, uint16_t* y) {
  int64_t i = 0;
  for (; i + 32 <= n; i += 32) {
    const __m512bh v = _mm512_cvtne2ps_pbh(_mm512_loadu_ps(x + i + 16), _mm512_loadu_ps(x + i));
    _mm512_storeu_si512(reinterpret_cast<void*>(y + i), reinterpret_cast<__m512i>(v));
  }
  return i;
}

// Rounds x[0, n) into y, in parallel above a few hundred kB when not in a parallel region.
void RoundParallel(const float* x, int64_t n, uint16_t* y) {
  constexpr int64_t kBlock = int64_t{1} << 16;
  const int64_t blocks = (n + kBlock - 1) / kBlock;
  const int threads = omp_in_parallel() ? 1 : static_cast<int>(std::min<int64_t>(omp_get_max_threads(), blocks / 2));
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (int64_t b = 0; b < blocks; ++b) {
    const int64_t lo = b * kBlock, hi = std::min(n, lo + kBlock);
    RoundToBf16(x + lo, hi - lo, y + lo);
  }
}

// A bf16 operand: the parameters' copy when the matrix lies inside them, else rounded into scratch.
struct Bf16Mat {
  const uint16_t* data;
  int64_t row_stride, col_stride;
};

Bf16Mat ToBf16(const MatRef& m, const Bf16Params* p, AlignedVector<uint16_t>& scratch) {
  const int64_t span = (m.rows - 1) * m.row_stride + (m.cols - 1) * m.col_stride + 1;  // elements spanned
  if (p && m.data >= p->fp32 && m.data + span <= p->fp32 + p->size)
    return {p->bf16 + (m.data - p->fp32), m.row_stride, m.col_stride};
  uint16_t* out = Reserve(scratch, span);
  RoundParallel(m.data, span, out);
  return {out, m.row_stride, m.col_stride};
}

// oneDNN runs single-threaded here: GemmBf16 splits the work itself, as Gemm() does, so that
// small products stay on the calling thread (gemm.h says why). oneDNN sizes its threads from
// omp_get_max_threads() when a primitive is made and when it runs.
class OneOmpThread {
 public:
  OneOmpThread() : saved_(omp_get_max_threads()) { omp_set_num_threads(1); }
  ~OneOmpThread() { omp_set_num_threads(saved_); }

 private:
  int saved_;
};

struct Key {
  int64_t m, n, k, ars, acs, brs, bcs, ldc;
  bool accumulate;
  bool operator==(const Key& o) const {
    return m == o.m && n == o.n && k == o.k && ars == o.ars && acs == o.acs && brs == o.brs && bcs == o.bcs &&
           ldc == o.ldc && accumulate == o.accumulate;
  }
};
struct KeyHash {
  size_t operator()(const Key& key) const {
    const int64_t v[] = {key.m, key.n, key.k, key.ars, key.acs, key.brs, key.bcs, key.ldc, key.accumulate};
    uint64_t h = 1469598103934665603ull;
    for (int64_t x : v) h = (h ^ static_cast<uint64_t>(x)) * 1099511628211ull;
    return static_cast<size_t>(h);
  }
};
struct Primitive {
  dnnl::matmul matmul;
  dnnl::memory a, b, c, scratchpad;
  size_t scratchpad_bytes;
};

dnnl::engine& Engine() {
  static dnnl::engine engine(dnnl::engine::kind::cpu, 0);
  return engine;
}

Primitive MakePrimitive(const Key& key) {
  using dt = dnnl::memory::data_type;
  const dnnl::memory::desc a({key.m, key.k}, dt::bf16, {key.ars, key.acs});
  const dnnl::memory::desc b({key.k, key.n}, dt::bf16, {key.brs, key.bcs});
  const dnnl::memory::desc c({key.m, key.n}, dt::f32, {key.ldc, 1});
  dnnl::primitive_attr attr;
  // The caller's scratchpad (one per thread, grown to the largest need) rather than one per
  // primitive: a process caches dozens of primitives, each of which would hold its own.
  attr.set_scratchpad_mode(dnnl::scratchpad_mode::user);
  if (key.accumulate) {
    dnnl::post_ops ops;
    ops.append_sum(1.0f);
    attr.set_post_ops(ops);
  }
  const dnnl::matmul::primitive_desc pd(dnnl::matmul::desc(a, b, c), attr, Engine());
  const dnnl::memory::desc scratch = pd.scratchpad_desc();
  return {dnnl::matmul(pd),
          dnnl::memory(a, Engine(), DNNL_MEMORY_NONE),
          dnnl::memory(b, Engine(), DNNL_MEMORY_NONE),
          dnnl::memory(c, Engine(), DNNL_MEMORY_NONE),
          dnnl::memory(scratch, Engine(), DNNL_MEMORY_NONE),
          scratch.get_size()};
}

// One single-threaded oneDNN product: c [m, n] (+)= a [m, k] · b [k, n].
void RunBlock(float* c, int64_t ldc, const Bf16Mat& a, const Bf16Mat& b, int64_t m, int64_t n, int64_t k,
              bool accumulate) {
  // Distinct shapes are few (layers, minibatch and chunk sizes, thread blocks); the bound only
  // keeps a process that sees ever new shapes from growing without limit.
  constexpr size_t kMaxCached = 512;
  thread_local std::unordered_map<Key, Primitive, KeyHash> cache;
  thread_local dnnl::stream stream(Engine());
  thread_local AlignedVector<uint8_t> scratchpad;
  OneOmpThread one_thread;
  const Key key{m, n, k, a.row_stride, a.col_stride, b.row_stride, b.col_stride, ldc, accumulate};
  auto it = cache.find(key);
  if (it == cache.end()) {
    if (cache.size() >= kMaxCached) cache.clear();
    try {
      it = cache.emplace(key, MakePrimitive(key)).first;
    } catch (const dnnl::error& e) {
      throw std::runtime_error("bf16 matmul [" + std::to_string(m) + ", " + std::to_string(k) + "] x [" +
                               std::to_string(k) + ", " + std::to_string(n) + "]: oneDNN: " + e.what());
    }
  }
  Primitive& p = it->second;
  p.a.set_data_handle(const_cast<uint16_t*>(a.data));
  p.b.set_data_handle(const_cast<uint16_t*>(b.data));
  p.c.set_data_handle(c);
  p.scratchpad.set_data_handle(Reserve(scratchpad, static_cast<int64_t>(std::max<size_t>(p.scratchpad_bytes, 1))));
  p.matmul.execute(stream, {{DNNL_ARG_SRC, p.a},
                            {DNNL_ARG_WEIGHTS, p.b},
                            {DNNL_ARG_DST, p.c},
                            {DNNL_ARG_SCRATCHPAD, p.scratchpad}});
  stream.wait();
}

}  // namespace

void RoundToBf16(const float* x, int64_t n, uint16_t* y) {
  static const bool vector = CpuHasBf16();
  int64_t i = vector ? RoundAvx512Bf16(x, n, y) : 0;
  for (; i < n; ++i) y[i] = RoundOne(x[i]);
}

void GemmBf16(const OutRef& c, const MatRef& a, const MatRef& b, bool accumulate, bool serial,
              const Bf16Params* params) {
  const int64_t m = c.rows, n = c.cols, k = a.cols;
  if (a.rows != m || b.rows != k || b.cols != n)
    throw std::invalid_argument("GemmBf16: [" + std::to_string(m) + ", " + std::to_string(n) + "] = [" +
                                std::to_string(a.rows) + ", " + std::to_string(a.cols) + "] x [" +
                                std::to_string(b.rows) + ", " + std::to_string(b.cols) + "]");
  if (m == 0 || n == 0) return;
  if (k == 0) {
    if (!accumulate)
      for (int64_t i = 0; i < m; ++i) std::fill(c.data + i * c.ld, c.data + i * c.ld + n, 0.0f);
    return;
  }
  thread_local AlignedVector<uint16_t> a_scratch, b_scratch;
  const Bf16Mat A = ToBf16(a, params, a_scratch), B = ToBf16(b, params, b_scratch);

  SplitProduct(
      m, n, k, serial, [&] { RunBlock(c.data, c.ld, A, B, m, n, k, accumulate); },
      [&](bool by_rows, int64_t lo, int64_t hi) {
        if (by_rows)
          RunBlock(c.data + lo * c.ld, c.ld, {A.data + lo * A.row_stride, A.row_stride, A.col_stride}, B, hi - lo, n,
                   k, accumulate);
        else
          RunBlock(c.data + lo, c.ld, A, {B.data + lo * B.col_stride, B.row_stride, B.col_stride}, m, hi - lo, k,
                   accumulate);
      });
}

}  // namespace qs::nn
