// bf16 precision (common/nn/bf16_gemm.h, network.precision): the rounding, the GEMM against its
// worst-case bound, each layer and the whole thesis network against the fp32 path, the
// parameters' bf16 copy, and the fallback when the CPU has no AVX512_BF16.
//
// The bounds (docs/network.md, "Precision"). bf16 keeps 8 significant bits, so rounding to nearest
// moves a value by at most u = 2^-8 of itself. A product of two rounded operands is exact in fp32,
// so one output of a GEMM with K terms is off by at most
//     (2u + u²) · Σ|a||b|  (the operands)  +  K · 2^-23 · Σ|a||b|  (fp32 sums, generously)
// from the exact value; against the fp32 path add that path's own K · 2^-24 · Σ|a||b|. The
// layers that are one GEMM plus a bias (Linear, Conv2d; forward and each backward product) are
// held to this bound element by element, with Σ|a||b| computed by the same layer on absolute
// values. The LSTM and the whole network compound products through nonlinearities and time, so
// they are held to relative L2 errors per tensor, against bounds set about 3x above what was
// measured (the figures are in docs/network.md).
#include "common/nn/bf16_gemm.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "common/logging.h"
#include "common/nn/conv2d.h"
#include "common/nn/gemm.h"
#include "common/nn/linear.h"
#include "common/nn/lstm.h"
#include "common/nn/policy_net.h"
#include "common/nn/precision.h"
#include "common/nn/relu.h"
#include "common/nn/tensor.h"
#include "common/random.h"

namespace qs::nn {
namespace {

constexpr double kU = 1.0 / 256;  // bf16 unit roundoff, 2^-8

// Tolerance factor on Σ|a||b| for one output of a K-term product, bf16 against fp32.
double GemmFactor(int64_t k) { return 2 * kU + kU * kU + 3.0 * k * std::ldexp(1.0, -24); }

#define SKIP_WITHOUT_BF16() \
  if (!CpuHasBf16()) GTEST_SKIP() << "this CPU has no AVX512_BF16 (or QS_NO_BF16 is set)"

std::vector<float> Random(int64_t n, Rng& rng, double lo = -1, double hi = 1) {
  std::vector<float> v(static_cast<size_t>(n));
  for (auto& x : v) x = static_cast<float>(rng.Uniform(lo, hi));
  return v;
}
// Appends `pairs` pairs of floats: one of any bit pattern (NaNs, infinities, subnormals
// included) and one uniform in [-range, range].
void AppendRandomFloats(std::vector<float>* x, int pairs, double range, Rng& rng) {
  for (int i = 0; i < pairs; ++i) {
    const uint32_t bits = static_cast<uint32_t>(rng.Below(uint64_t{1} << 32));
    float f;
    std::memcpy(&f, &bits, sizeof f);
    x->push_back(f);
    x->push_back(static_cast<float>(rng.Uniform(-range, range)));
  }
}
std::vector<float> Abs(std::vector<float> v) {
  for (auto& x : v) x = std::abs(x);
  return v;
}

// Rounding to nearest even written independently of the implementation: the two bf16 neighbours
// of x and the nearer in double arithmetic.
uint16_t ReferenceRound(float x) {
  uint32_t u;
  std::memcpy(&u, &x, sizeof u);
  if (std::isnan(x)) return static_cast<uint16_t>((u >> 16) | 0x40);
  if (std::fpclassify(x) == FP_SUBNORMAL || x == 0) return static_cast<uint16_t>((u >> 16) & 0x8000);
  const uint32_t lo = u & 0xffff0000u, hi = lo + 0x10000u;
  float flo, fhi;
  std::memcpy(&flo, &lo, sizeof flo);
  std::memcpy(&fhi, &hi, sizeof fhi);
  if (std::isinf(x)) return static_cast<uint16_t>(u >> 16);
  const double dlo = std::abs(double(x) - double(flo));
  const double dhi = std::isinf(fhi) ? std::abs(double(x) - std::ldexp(1.0, 128) * (x < 0 ? -1 : 1))
                                     : std::abs(double(x) - double(fhi));
  if (dlo < dhi || (dlo == dhi && ((lo >> 16) & 1) == 0)) return static_cast<uint16_t>(lo >> 16);
  return static_cast<uint16_t>(hi >> 16);
}

TEST(Bf16Test, RoundingIsNearestEvenWithSpecialValues) {
  Rng rng(1);
  std::vector<float> x = {0.0f, -0.0f, 1.0f, -1.0f, 1.00390625f /* tie, even below */, 1.01171875f /* tie, odd */,
                          std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
                          std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::max(),
                          std::numeric_limits<float>::denorm_min(), -1e-40f, std::numeric_limits<float>::min(),
                          3.4e38f /* above the largest bf16's midpoint: rounds up to infinity */};
  AppendRandomFloats(&x, 5000, 10, rng);
  std::vector<uint16_t> y(x.size());
  RoundToBf16(x.data(), static_cast<int64_t>(x.size()), y.data());  // vector body, scalar tail
  for (size_t i = 0; i < x.size(); ++i) {
    const uint16_t want = ReferenceRound(x[i]);
    if (std::isnan(x[i])) {
      EXPECT_TRUE(std::isnan(Bf16ToFloat(y[i]))) << "x[" << i << "] NaN";
      continue;
    }
    ASSERT_EQ(y[i], want) << "x[" << i << "] = " << x[i];
  }
  EXPECT_EQ(Bf16ToFloat(y[4]), 1.0f);      // tie to even (down)
  EXPECT_EQ(Bf16ToFloat(y[5]), 1.015625f);  // tie to even (up)
  EXPECT_TRUE(std::isinf(Bf16ToFloat(y[13])));
}

// Every product of a layer call in bf16, or every one in fp32.
LayerGemm EveryProduct(bool bf16) {
  const GemmMode m{bf16, nullptr};
  return {m, m, m};
}

struct GemmCase {
  int64_t m, n, k;
  bool ta, tb, accumulate, serial;
};

// C (+)= op(A)·op(B) through Gemm(, bf16) in a bf16 mode, against double over the exact operands (the
// worst-case bound) and over the bf16-rounded operands (only fp32 summation error remains).
void CheckGemm(const GemmCase& g) {
  Rng rng(2 + g.m + g.n * 7 + g.k * 13);
  const auto a = Random(g.m * g.k, rng), b = Random(g.k * g.n, rng), c0 = Random(g.m * g.n, rng);
  std::vector<float> c = c0;
  auto A = Mat(a.data(), g.ta ? g.k : g.m, g.ta ? g.m : g.k);
  auto B = Mat(b.data(), g.tb ? g.n : g.k, g.tb ? g.k : g.n);
  {
    const GemmMode bf16{true, nullptr};
    auto C = Mat(c.data(), g.m, g.n);
    if (g.ta && g.tb) g.serial ? GemmSerial(C, A.transpose(), B.transpose(), g.accumulate, bf16)
                               : Gemm(C, A.transpose(), B.transpose(), g.accumulate, bf16);
    else if (g.ta) g.serial ? GemmSerial(C, A.transpose(), B, g.accumulate, bf16) : Gemm(C, A.transpose(), B, g.accumulate, bf16);
    else if (g.tb) g.serial ? GemmSerial(C, A, B.transpose(), g.accumulate, bf16) : Gemm(C, A, B.transpose(), g.accumulate, bf16);
    else g.serial ? GemmSerial(C, A, B, g.accumulate, bf16) : Gemm(C, A, B, g.accumulate, bf16);
  }
  auto at = [&](int64_t i, int64_t p) { return double(g.ta ? a[p * g.m + i] : a[i * g.k + p]); };
  auto bt = [&](int64_t p, int64_t j) { return double(g.tb ? b[j * g.k + p] : b[p * g.n + j]); };
  auto r = [](double v) {
    float f = static_cast<float>(v);
    uint16_t h;
    RoundToBf16(&f, 1, &h);
    return double(Bf16ToFloat(h));
  };
  double worst_bound = 0, worst_emulated = 0, largest_rel = 0;
  for (int64_t i = 0; i < g.m; ++i)
    for (int64_t j = 0; j < g.n; ++j) {
      double exact = g.accumulate ? c0[i * g.n + j] : 0, emulated = exact, sum_abs = 0;
      for (int64_t p = 0; p < g.k; ++p) {
        exact += at(i, p) * bt(p, j);
        emulated += r(at(i, p)) * r(bt(p, j));
        sum_abs += std::abs(at(i, p) * bt(p, j));
      }
      const double got = c[i * g.n + j], scale = sum_abs + (g.accumulate ? std::abs(c0[i * g.n + j]) : 0) + 1e-30;
      worst_bound = std::max(worst_bound, std::abs(got - exact) / (GemmFactor(g.k) * scale));
      worst_emulated = std::max(worst_emulated, std::abs(got - emulated) / (g.k * std::ldexp(1.0, -22) * scale));
      largest_rel = std::max(largest_rel, std::abs(got - exact) / scale);
    }
  const std::string what = std::to_string(g.m) + "x" + std::to_string(g.n) + "x" + std::to_string(g.k) +
                           (g.ta ? " A^T" : "") + (g.tb ? " B^T" : "") + (g.accumulate ? " +=" : "") +
                           (g.serial ? " serial" : "");
  EXPECT_LE(worst_bound, 1.0) << what << ": beyond the bf16 worst-case bound";
  EXPECT_LE(worst_emulated, 1.0) << what << ": not bf16 operands summed in fp32";
  EXPECT_GT(largest_rel, 1e-4) << what << ": no bf16 rounding visible (ran in fp32?)";
}

TEST(Bf16Test, GemmIsWithinTheBoundForEveryLayoutAndSplit) {
  SKIP_WITHOUT_BF16();
  for (bool ta : {false, true})
    for (bool tb : {false, true})
      for (bool acc : {false, true}) {
        CheckGemm({7, 5, 33, ta, tb, acc, true});
        CheckGemm({37, 19, 300, ta, tb, acc, false});
        CheckGemm({300, 40, 400, ta, tb, acc, false});  // above kParallelWork: split by rows
        CheckGemm({24, 700, 300, ta, tb, acc, false});  // split by columns
      }
}

TEST(Bf16Test, ShapeMismatchIsAnError) {
  std::vector<float> a(6), b(6), c(4);
  EXPECT_THROW(GemmBf16({c.data(), 2, 2, 2}, {a.data(), 2, 3, 3, 1}, {b.data(), 2, 3, 3, 1}, false, true, nullptr),
               std::invalid_argument);
}

// y_bf16 against y_fp32 element by element: |d| <= GemmFactor(k) * bound + tiny.
void ExpectWithinBound(const std::string& what, const std::vector<float>& bf16, const std::vector<float>& fp32,
                       const std::vector<float>& bound, int64_t k) {
  ASSERT_EQ(bf16.size(), fp32.size());
  double worst = 0, largest = 0;
  for (size_t i = 0; i < bf16.size(); ++i) {
    const double d = std::abs(double(bf16[i]) - fp32[i]);
    worst = std::max(worst, d / (GemmFactor(k) * bound[i] + 1e-30));
    largest = std::max(largest, d / (bound[i] + 1e-30));
  }
  EXPECT_LE(worst, 1.0) << what;
  EXPECT_GT(largest, 1e-4) << what << ": no bf16 rounding visible";
}

TEST(Bf16Test, LinearForwardAndBackwardWithinTheBound) {
  SKIP_WITHOUT_BF16();
  Rng rng(3);
  const LinearShape s{300, 70};
  const int64_t n = 40;
  const auto x = Random(n * s.in, rng), w = Random(s.out * s.in, rng, -0.1, 0.1), b = Random(s.out, rng),
             dy = Random(n * s.out, rng);
  auto run = [&](bool bf16, const std::vector<float>& xx, const std::vector<float>& ww, const std::vector<float>& bb,
                 const std::vector<float>& ddy, std::vector<float>& y, std::vector<float>& dx, std::vector<float>& dw) {
    const LayerGemm mode = EveryProduct(bf16);
    y.assign(n * s.out, 0);
    dx.assign(n * s.in, 0);
    dw.assign(s.out * s.in, 0);
    std::vector<float> db(s.out, 0);
    LinearForward<float>(s, n, xx.data(), ww.data(), bb.data(), y.data(), mode);
    LinearBackward<float>(s, n, xx.data(), ww.data(), ddy.data(), dx.data(), dw.data(), db.data(), mode);
  };
  std::vector<float> y16, dx16, dw16, y32, dx32, dw32, yb, dxb, dwb;
  run(true, x, w, b, dy, y16, dx16, dw16);
  run(false, x, w, b, dy, y32, dx32, dw32);
  run(false, Abs(x), Abs(w), std::vector<float>(s.out, 0), Abs(dy), yb, dxb, dwb);  // Σ|a||b| of each product
  ExpectWithinBound("linear forward", y16, y32, yb, s.in);
  ExpectWithinBound("linear dx", dx16, dx32, dxb, s.out);
  ExpectWithinBound("linear dw", dw16, dw32, dwb, n);
}

TEST(Bf16Test, Conv2dForwardAndBackwardWithinTheBound) {
  SKIP_WITHOUT_BF16();
  Rng rng(4);
  // conv2 of the thesis encoder on a few samples, and conv1 reading uint8 images.
  for (const bool first : {false, true}) {
    const Conv2dShape s = first ? Conv2dShape{84, 84, 1, 32, 8, 4} : Conv2dShape{20, 20, 32, 64, 4, 2};
    const int64_t n = 6, P = s.patch();
    std::vector<uint8_t> img(n * s.in_size());
    for (auto& v : img) v = static_cast<uint8_t>(rng.Below(256));
    const auto act = Random(n * s.in_size(), rng), w = Random(s.weight_size(), rng, -0.1, 0.1),
               b = Random(s.out_c, rng), dout = Random(n * s.out_size(), rng);
    auto run = [&](bool bf16, const std::vector<float>& in, const std::vector<float>& ww, const std::vector<float>& dd,
                   std::vector<float>& y, std::vector<float>& dw, std::vector<float>& din) {
      const LayerGemm mode = EveryProduct(bf16);
      y.assign(n * s.out_size(), 0);
      dw.assign(s.weight_size(), 0);
      din.assign(n * s.in_size(), 0);
      std::vector<float> bias(s.out_c, 0), db(s.out_c, 0);
      if (ww.data() == w.data()) bias = b;
      if (first) {
        Conv2dForward<float, uint8_t>(s, n, img.data(), s.in_size(), 1.0f / 255, ww.data(), bias.data(), y.data(), mode);
        Conv2dBackward<float, uint8_t>(s, n, img.data(), s.in_size(), 1.0f / 255, ww.data(), dd.data(), dw.data(),
                                       db.data(), nullptr, mode);
      } else {
        Conv2dForward<float, float>(s, n, in.data(), s.in_size(), 1.0f, ww.data(), bias.data(), y.data(), mode);
        Conv2dBackward<float, float>(s, n, in.data(), s.in_size(), 1.0f, ww.data(), dd.data(), dw.data(), db.data(),
                                     din.data(), mode);
      }
    };
    std::vector<float> y16, dw16, din16, y32, dw32, din32, yb, dwb, dinb;
    run(true, act, w, dout, y16, dw16, din16);
    run(false, act, w, dout, y32, dw32, din32);
    run(false, Abs(act), Abs(w), Abs(dout), yb, dwb, dinb);
    const std::string name = first ? "conv1 (uint8)" : "conv2";
    ExpectWithinBound(name + " forward", y16, y32, yb, P);
    ExpectWithinBound(name + " dw", dw16, dw32, dwb, n * s.out_h() * s.out_w());
    if (!first) ExpectWithinBound(name + " dx", din16, din32, dinb, s.out_c * s.kernel * s.kernel);
  }
}

// The ReLU on stored bf16 activations is the fp32 ReLU followed by the rounding, and its backward
// mask is the fp32 mask of the rounded value, for every kind of value.
TEST(Bf16Test, ReluOnBf16ActivationsCommutesWithTheRounding) {
  Rng rng(6);
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> x = {0.0f, -0.0f, 1.0f, -1.0f, inf, -inf, std::numeric_limits<float>::quiet_NaN(),
                          -std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::min(),
                          -std::numeric_limits<float>::min(), std::numeric_limits<float>::denorm_min()};
  AppendRandomFloats(&x, 3000, 2, rng);
  const int64_t n = static_cast<int64_t>(x.size());
  std::vector<Bf16> stored(x.size());
  RoundToBf16(x.data(), n, reinterpret_cast<uint16_t*>(stored.data()));
  ReluForward(n, stored.data());
  std::vector<float> relu = x;
  ReluForward<float>(n, relu.data());
  std::vector<uint16_t> want(x.size());
  RoundToBf16(relu.data(), n, want.data());
  std::vector<float> dy(x.size(), 1.0f);
  ReluBackward(n, stored.data(), dy.data());
  for (int64_t i = 0; i < n; ++i) {
    ASSERT_EQ(stored[i].bits, want[i]) << "x[" << i << "] = " << x[i];
    const float r = Bf16ToFloat(want[i]);
    ASSERT_EQ(dy[i], r > 0 ? 1.0f : 0.0f) << "x[" << i << "] = " << x[i];
  }
}

// bf16 precision stores conv1's and conv2's outputs in Bf16: a Bf16 output is the fp32 output
// rounded, and a Bf16 input gives what its values in fp32 give, bit for bit, forward and backward.
TEST(Bf16Test, Conv2dWithBf16StorageIsTheRoundedFp32Path) {
  SKIP_WITHOUT_BF16();
  Rng rng(7);
  const LayerGemm mode = EveryProduct(true);
  const Conv2dShape s{20, 20, 32, 64, 4, 2}, s1{84, 84, 1, 32, 8, 4};
  const int64_t n = 40;  // several chunks, run on the OpenMP threads
  std::vector<uint8_t> img(n * s1.in_size());
  for (auto& v : img) v = static_cast<uint8_t>(rng.Below(256));
  const auto w1 = Random(s1.weight_size(), rng, -0.1, 0.1), b1 = Random(s1.out_c, rng),
             w = Random(s.weight_size(), rng, -0.1, 0.1), b = Random(s.out_c, rng),
             dout = Random(n * s.out_size(), rng);
  // Bf16 out from uint8 images (conv1).
  std::vector<float> y1(n * s1.out_size());
  std::vector<Bf16> y1_bf16(y1.size());
  Conv2dForward<float, uint8_t>(s1, n, img.data(), s1.in_size(), 1.0f / 255, w1.data(), b1.data(), y1.data(), mode);
  Conv2dForward<float, uint8_t>(s1, n, img.data(), s1.in_size(), 1.0f / 255, w1.data(), b1.data(), y1_bf16.data(), mode);
  std::vector<uint16_t> rounded(y1.size());
  RoundToBf16(y1.data(), static_cast<int64_t>(y1.size()), rounded.data());
  for (size_t i = 0; i < y1.size(); ++i) ASSERT_EQ(y1_bf16[i].bits, rounded[i]) << "conv1 output " << i;
  // Bf16 in (conv2 reading conv1's output), to fp32 and to Bf16 out, and the backward.
  std::vector<float> in_fp32(y1.size());
  for (size_t i = 0; i < y1.size(); ++i) in_fp32[i] = static_cast<float>(y1_bf16[i]);
  std::vector<float> y_ref(n * s.out_size()), y(n * s.out_size());
  std::vector<Bf16> y_bf16(y.size());
  Conv2dForward<float, float>(s, n, in_fp32.data(), s.in_size(), 1.0f, w.data(), b.data(), y_ref.data(), mode);
  Conv2dForward<float, Bf16>(s, n, y1_bf16.data(), s.in_size(), 1.0f, w.data(), b.data(), y.data(), mode);
  Conv2dForward<float, Bf16>(s, n, y1_bf16.data(), s.in_size(), 1.0f, w.data(), b.data(), y_bf16.data(), mode);
  EXPECT_EQ(y, y_ref) << "Bf16 input";
  rounded.resize(y_ref.size());
  RoundToBf16(y_ref.data(), static_cast<int64_t>(y_ref.size()), rounded.data());
  for (size_t i = 0; i < y.size(); ++i) ASSERT_EQ(y_bf16[i].bits, rounded[i]) << "conv2 output " << i;
  std::vector<float> dw_ref(s.weight_size(), 0), db_ref(s.out_c, 0), din_ref(n * s.in_size(), 0);
  std::vector<float> dw(dw_ref), db(db_ref), din(din_ref);
  Conv2dBackward<float, float>(s, n, in_fp32.data(), s.in_size(), 1.0f, w.data(), dout.data(), dw_ref.data(),
                               db_ref.data(), din_ref.data(), mode);
  Conv2dBackward<float, Bf16>(s, n, y1_bf16.data(), s.in_size(), 1.0f, w.data(), dout.data(), dw.data(), db.data(),
                              din.data(), mode);
  EXPECT_EQ(dw, dw_ref);
  EXPECT_EQ(db, db_ref);
  EXPECT_EQ(din, din_ref);
}

double RelativeL2(const float* got, const float* want, int64_t n) {
  double num = 0, den = 0;
  for (int64_t i = 0; i < n; ++i) {
    num += (double(got[i]) - want[i]) * (double(got[i]) - want[i]);
    den += double(want[i]) * want[i];
  }
  return std::sqrt(num / std::max(den, 1e-300));
}

TEST(Bf16Test, LstmWithinRelativeBounds) {
  SKIP_WITHOUT_BF16();
  Rng rng(5);
  const LstmShape s{832, 256};
  const int64_t T = 16, B = 4, N = T * B, H = s.hidden, G = 4 * H;
  const auto x = Random(N * s.in, rng), w_ih = Random(G * s.in, rng, -0.05, 0.05),
             w_hh = Random(G * H, rng, -0.06, 0.06), b_ih = Random(G, rng, -0.1, 0.1), b_hh = Random(G, rng, -0.1, 0.1),
             h0 = Random(B * H, rng), c0 = Random(B * H, rng), dh = Random(N * H, rng);
  std::vector<uint8_t> starts(N, 0);
  starts[5 * B + 1] = 1;
  struct Out {
    std::vector<float> gates, hp, cp, c, h, dgates, dx, dw_ih, dw_hh, db_ih, db_hh, dh0, dc0;
  };
  auto run = [&](bool bf16) {
    const LayerGemm mode = EveryProduct(bf16);
    Out o{std::vector<float>(N * G), std::vector<float>(N * H), std::vector<float>(N * H), std::vector<float>(N * H),
          std::vector<float>(N * H), std::vector<float>(N * G), std::vector<float>(N * s.in, 0),
          std::vector<float>(G * s.in, 0), std::vector<float>(G * H, 0), std::vector<float>(G, 0),
          std::vector<float>(G, 0), std::vector<float>(B * H, 0), std::vector<float>(B * H, 0)};
    const LstmCache<float> cache{o.gates.data(), o.hp.data(), o.cp.data(), o.c.data(), o.h.data()};
    LstmForward<float>(s, T, B, x.data(), starts.data(), h0.data(), c0.data(), w_ih.data(), w_hh.data(), b_ih.data(),
                       b_hh.data(), cache, mode);
    LstmBackward<float>(s, T, B, x.data(), starts.data(), w_ih.data(), w_hh.data(), cache, dh.data(), o.dgates.data(),
                        o.dx.data(), o.dw_ih.data(), o.dw_hh.data(), o.db_ih.data(), o.db_hh.data(), o.dh0.data(),
                        o.dc0.data(), mode);
    return o;
  };
  const Out a = run(true), b = run(false);
  const struct {
    const char* name;
    const std::vector<float>&got, &want;
  } tensors[] = {{"h", a.h, b.h},         {"c", a.c, b.c},         {"dx", a.dx, b.dx},       {"dw_ih", a.dw_ih, b.dw_ih},
                 {"dw_hh", a.dw_hh, b.dw_hh}, {"db_ih", a.db_ih, b.db_ih}, {"dh0", a.dh0, b.dh0}, {"dc0", a.dc0, b.dc0}};
  for (const auto& t : tensors) {
    const double e = RelativeL2(t.got.data(), t.want.data(), static_cast<int64_t>(t.want.size()));
    EXPECT_LE(e, 1e-2) << "lstm " << t.name;
    EXPECT_GT(e, 1e-5) << "lstm " << t.name << ": no bf16 rounding visible";
  }
}

// The thesis network (3,774,887 parameters) on random observations and a random linear loss.
struct NetRun {
  std::vector<float> logits, values, grads, final_h;
};
NetRun RunNetwork(PolicyNetConfig cfg, const std::vector<float>* params = nullptr) {
  cfg.init_seed = 21;
  PolicyNet net(cfg);
  Rng rng(22);
  if (params) std::copy(params->begin(), params->end(), net.params());
  const int64_t T = 8, B = 4, N = T * B, S = cfg.image_size, C = cfg.inputs.channels(), A = cfg.n_actions,
                H = cfg.state_size();
  std::vector<uint8_t> obs(N * C * S * S);
  for (auto& v : obs) v = static_cast<uint8_t>(rng.Below(256));
  // Aligned, as the network's own buffers: where a buffer lies can decide Eigen's summation order
  // (AlignedVector, common/nn/tensor.h), and the fallback test compares bits.
  auto aligned = [&](int64_t n, double lo, double hi) {
    const auto v = Random(n, rng, lo, hi);
    return AlignedVector<float>(v.begin(), v.end());
  };
  const auto av = aligned(N * cfg.action_vector_size, 0, 1), h0 = aligned(B * H, -1, 1), c0 = aligned(B * H, -1, 1),
             dlogits = aligned(N * A, -1, 1), dvalues = aligned(N, -1, 1);
  AlignedVector<uint8_t> starts(N, 0);
  starts[3 * B + 2] = 1;
  net.Evaluate({PackedObs(obs.data(), av.data(), S), starts.data(), h0.data(), c0.data(), T, B});
  net.ZeroGrad();
  net.Backward(dlogits.data(), dvalues.data());
  NetRun r{{net.logits(), net.logits() + N * A}, {net.values(), net.values() + N},
           {net.grads(), net.grads() + net.num_params()}, {net.final_h(), net.final_h() + B * H}};
  return r;
}
NetRun RunThesisNetwork(Precision precision, const std::vector<float>* params = nullptr) {
  PolicyNetConfig cfg;
  cfg.precision = precision;
  return RunNetwork(cfg, params);
}

// The whole network compounds the products' rounding through ReLUs, the LSTM and back, and its
// gradients are sensitive to that: rounding only the weights (each scaled by 1 + U(-u, u), in
// fp32) already moves the gradient of most tensors by 5-15 % on this batch, through ReLUs whose
// input changes sign. So each tensor's gradient is held to an absolute bound and to that
// sensitivity: relative L2 error <= 0.15 and <= 2x the weights-only perturbation's (+ 0.01).
TEST(Bf16Test, ThesisNetworkOutputsAndEveryGradientWithinRelativeBounds) {
  SKIP_WITHOUT_BF16();
  const NetRun a = RunThesisNetwork(Precision::kBf16), b = RunThesisNetwork(Precision::kFp32);
  PolicyNet layout_net{PolicyNetConfig{}};
  std::vector<float> perturbed_params;
  {
    PolicyNetConfig cfg;
    cfg.init_seed = 21;  // as RunThesisNetwork
    const PolicyNet net(cfg);
    perturbed_params.assign(net.params(), net.params() + net.num_params());
    Rng rng(24);
    for (auto& x : perturbed_params) x *= 1.0f + static_cast<float>(rng.Uniform(-kU, kU));
  }
  const NetRun p = RunThesisNetwork(Precision::kFp32, &perturbed_params);
  const double logits = RelativeL2(a.logits.data(), b.logits.data(), b.logits.size());
  EXPECT_LE(logits, 2e-2) << "logits";
  EXPECT_GT(logits, 1e-5) << "no bf16 rounding visible";
  EXPECT_LE(RelativeL2(a.values.data(), b.values.data(), b.values.size()), 2e-2) << "values";
  EXPECT_LE(RelativeL2(a.final_h.data(), b.final_h.data(), b.final_h.size()), 2e-2) << "final h";
  double worst = 0;
  for (const auto& t : layout_net.layout().tensors()) {
    const double e = RelativeL2(a.grads.data() + t.offset, b.grads.data() + t.offset, t.size());
    const double sensitivity = RelativeL2(p.grads.data() + t.offset, b.grads.data() + t.offset, t.size());
    EXPECT_LE(e, 0.15) << t.name;
    EXPECT_LE(e, 2 * sensitivity + 0.01) << t.name << " (weights-only perturbation: " << sensitivity << ")";
    worst = std::max(worst, e);
  }
  std::printf("[ info ] bf16 against fp32: logits %.4f, worst gradient tensor %.4f (relative L2)\n", logits, worst);
}

// network.bf16_parts: a part switched off runs its products in fp32, bit for bit as an fp32
// network does, and the others stay bf16. The network of the shipped policies (a critic LSTM, a
// 256-wide first head layer), so that the critic part has an LSTM of its own.
TEST(Bf16Test, EachPartSwitchedOffRunsItsProductsInFp32) {
  SKIP_WITHOUT_BF16();
  auto run = [](Precision precision, Bf16Parts parts) {
    PolicyNetConfig cfg;
    cfg.critic_lstm = true;
    cfg.head_hidden_first = 256;
    cfg.precision = precision;
    cfg.bf16_parts = parts;
    return RunNetwork(cfg);
  };
  const NetRun fp32 = run(Precision::kFp32, {}), bf16 = run(Precision::kBf16, {});
  ASSERT_NE(bf16.logits, fp32.logits);
  ASSERT_NE(bf16.values, fp32.values);
  const Bf16Parts none{false, false, false, false, false, false};
  const NetRun off = run(Precision::kBf16, none);
  EXPECT_EQ(off.logits, fp32.logits) << "every part off is fp32";
  EXPECT_EQ(off.values, fp32.values);
  EXPECT_EQ(off.grads, fp32.grads);

  Bf16Parts actor_only = none;
  actor_only.actor_head = true;
  const NetRun actor = run(Precision::kBf16, actor_only);
  EXPECT_NE(actor.logits, fp32.logits) << "the policy head is bf16";
  EXPECT_EQ(actor.values, fp32.values) << "the value path is fp32";
  Bf16Parts critic_only = none;
  critic_only.critic = true;
  critic_only.lstm_input = critic_only.lstm_recurrent = true;  // the critic's LSTM, and the actor's
  const NetRun critic = run(Precision::kBf16, critic_only);
  EXPECT_NE(critic.values, fp32.values) << "the value head and critic LSTM are bf16";
  Bf16Parts recurrent_only = none;
  recurrent_only.lstm_recurrent = true;
  const NetRun recurrent = run(Precision::kBf16, recurrent_only);
  EXPECT_NE(recurrent.logits, fp32.logits) << "the per-step products are bf16";
  EXPECT_EQ(recurrent.values, fp32.values) << "the critic LSTM stays fp32 without the critic part";

  Bf16Parts no_dw;
  no_dw.weight_gradients = false;
  const NetRun fp32_dw = run(Precision::kBf16, no_dw);
  EXPECT_EQ(fp32_dw.logits, bf16.logits) << "the forward is the same bf16 forward";
  EXPECT_EQ(fp32_dw.values, bf16.values);
  EXPECT_NE(fp32_dw.grads, bf16.grads) << "the weight gradients are fp32";
  Bf16Parts no_encoders;
  no_encoders.encoders = false;
  const NetRun fp32_enc = run(Precision::kBf16, no_encoders);
  EXPECT_NE(fp32_enc.logits, bf16.logits);
  EXPECT_NE(fp32_enc.logits, fp32.logits);
}

TEST(Bf16Test, TheParametersCopyFollowsEveryWriteThroughParams) {
  SKIP_WITHOUT_BF16();
  PolicyNetConfig cfg;
  cfg.precision = Precision::kBf16;
  PolicyNet net(cfg);
  ASSERT_EQ(net.precision(), Precision::kBf16);
  Rng rng(23);
  const int64_t K = 3, S = cfg.image_size, H = cfg.state_size();
  std::vector<uint8_t> obs(K * 3 * S * S), starts(K, 1);
  for (auto& v : obs) v = static_cast<uint8_t>(rng.Below(256));
  const auto av = Random(K * cfg.action_vector_size, rng, 0, 1);
  auto act = [&](PolicyNet& p) {
    std::vector<float> h(K * H, 0), c(K * H, 0), logits(K * cfg.n_actions), value(K), logp(K);
    std::vector<int32_t> a(K);
    p.Act({PackedObs(obs.data(), av.data(), S), starts.data(), h.data(), c.data(), K},
          {h.data(), c.data(), a.data(), logp.data(), value.data(), logits.data()}, ActMode::kGreedy, nullptr);
    logits.insert(logits.end(), value.begin(), value.end());
    return logits;
  };
  const auto before = act(net);
  // Halve the critic's output weights: the next Act must see it, exactly as a fresh network would.
  for (const auto& t : net.layout().tensors())
    if (t.name == "critic.out.weight")
      for (int64_t i = 0; i < t.size(); ++i) net.params()[t.offset + i] *= 0.5f;
  const auto after = act(net);
  PolicyNet fresh(cfg);
  std::copy(net.params(), net.params() + net.num_params(), fresh.params());
  EXPECT_EQ(after, act(fresh));
  EXPECT_NE(after, before);
}

// Without AVX512_BF16 (forced off here) a bf16 network runs fp32: one warning, the fp32 path's
// bits, no illegal instruction. In a fresh process ("threadsafe" death tests re-execute the test
// binary), since the warning is once per process.
// The child of the death test below: exits 0 when a bf16 network, with the instructions forced
// off, computes the fp32 network's bits.
[[noreturn]] void RunBf16NetworkWithoutTheInstructions() {
  SetupLogging("bf16-test");  // to stderr, as every binary logs
  setenv("QS_NO_BF16", "1", 1);
  if (CpuHasBf16()) std::exit(2);
  const NetRun bf16 = RunThesisNetwork(Precision::kBf16);
  const NetRun fp32 = RunThesisNetwork(Precision::kFp32);
  const bool same = bf16.logits == fp32.logits && bf16.values == fp32.values && bf16.grads == fp32.grads;
  std::exit(same ? 0 : 1);
}

TEST(Bf16DeathTest, WithoutTheInstructionsBf16FallsBackToFp32WithOneWarning) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(RunBf16NetworkWithoutTheInstructions(), ::testing::ExitedWithCode(0),
              "network.precision bf16: this CPU has no AVX512_BF16 \\(QS_NO_BF16 is set\\); the network runs in fp32");
}

TEST(Bf16Test, PrecisionNamesAndBadValues) {
  EXPECT_EQ(ParsePrecision("network.precision", "bf16"), Precision::kBf16);
  EXPECT_EQ(ParsePrecision("network.precision", "fp32"), Precision::kFp32);
  EXPECT_STREQ(PrecisionName(Precision::kBf16), "bf16");
  try {
    ParsePrecision("network.precision", "fp16");
    FAIL() << "fp16 accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("network.precision = fp16: one of fp32, bf16"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace qs::nn
