// Every layer: forward against a direct computation, backward against finite differences.
#include <gtest/gtest.h>

#include <cmath>
#include <tuple>
#include <vector>

#include "common/nn/categorical.h"
#include "common/nn/concat.h"
#include "common/nn/conv2d.h"
#include "common/nn/gemm.h"
#include "common/nn/linear.h"
#include "common/nn/lstm.h"
#include "common/nn/mlp_head.h"
#include "common/nn/relu.h"
#include "common/nn/tensor.h"
#include "tests/common/nn/gradcheck.h"

namespace qs::nn {
namespace {

using qs::testing::CheckGradient;
using qs::testing::Dot;
using qs::testing::GradientMatches;
using qs::testing::RandomVector;

TEST(LinearTest, ForwardIsXWtPlusB) {
  const LinearShape s{3, 2};
  const std::vector<float> x = {1, 2, 3, -1, 0, 1};      // [2, 3]
  const std::vector<float> w = {1, 0, -1, 0.5, 0.5, 0};  // [2, 3]
  const std::vector<float> b = {0.25f, -1};
  std::vector<float> y(4);
  LinearForward<float>(s, 2, x.data(), w.data(), b.data(), y.data(), kFp32Gemm);
  EXPECT_FLOAT_EQ(y[0], 1 - 3 + 0.25f);
  EXPECT_FLOAT_EQ(y[1], 0.5f + 1 - 1);
  EXPECT_FLOAT_EQ(y[2], -1 - 1 + 0.25f);
  EXPECT_FLOAT_EQ(y[3], -0.5f - 1);
}

TEST(LinearTest, BackwardMatchesFiniteDifferences) {
  Rng rng(1);
  const LinearShape s{7, 5};
  const int64_t n = 4;
  auto x = RandomVector(n * s.in, rng), w = RandomVector(s.out * s.in, rng), b = RandomVector(s.out, rng);
  const auto r = RandomVector(n * s.out, rng);  // loss = Σ r ⊙ y
  std::vector<double> y(n * s.out);
  auto loss = [&] {
    LinearForward<double>(s, n, x.data(), w.data(), b.data(), y.data(), kFp32Gemm);
    return Dot(r, y.data());
  };
  std::vector<double> dx(x.size(), 0.5), dw(w.size(), 0.0), db(b.size(), 0.0);  // dx starts nonzero: +=
  loss();
  LinearBackward<double>(s, n, x.data(), w.data(), r.data(), dx.data(), dw.data(), db.data(), kFp32Gemm);
  for (auto& v : dx) v -= 0.5;
  EXPECT_TRUE(GradientMatches("dx", CheckGradient(x.data(), x.size(), dx.data(), loss)));
  EXPECT_TRUE(GradientMatches("dw", CheckGradient(w.data(), w.size(), dw.data(), loss)));
  EXPECT_TRUE(GradientMatches("db", CheckGradient(b.data(), b.size(), db.data(), loss)));
}

TEST(GemmTest, SplitProductsEqualTheDirectProduct) {
  Rng rng(11);
  // Tall (split by rows), wide (split by columns), transposed operands, accumulate; all above
  // the parallel threshold.
  for (const auto& [m, k, n] : {std::tuple{int64_t{301}, int64_t{200}, int64_t{150}},
                                std::tuple{int64_t{40}, int64_t{300}, int64_t{900}}}) {
    ASSERT_GT(double(m) * k * n, kParallelWork);
    const auto a = RandomVector(m * k, rng), bt = RandomVector(n * k, rng);  // a [m, k], bt [n, k]
    std::vector<double> c(m * n, 1.0);
    Gemm(Mat(c.data(), m, n), Mat(a.data(), m, k), Mat(bt.data(), n, k).transpose(), true, GemmMode{});
    const MatR<double> ref = MatR<double>::Ones(m, n) + Mat(a.data(), m, k) * Mat(bt.data(), n, k).transpose();
    EXPECT_LT((Mat(c.data(), m, n) - ref).cwiseAbs().maxCoeff(), 1e-10) << m << "x" << n;
    std::vector<double> ct(n * m);
    Gemm(Mat(ct.data(), n, m), Mat(bt.data(), n, k), Mat(a.data(), m, k).transpose(), false, GemmMode{});
    EXPECT_LT((Mat(ct.data(), n, m) - ref.transpose() + MatR<double>::Ones(n, m)).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(ReluTest, ForwardAndBackward) {
  std::vector<double> x = {-1, 0, 2, -0.5, 3};
  ReluForward<double>(5, x.data());
  EXPECT_EQ(x, (std::vector<double>{0, 0, 2, 0, 3}));
  std::vector<double> dy = {1, 2, 3, 4, 5};
  ReluBackward<double>(5, x.data(), dy.data());
  EXPECT_EQ(dy, (std::vector<double>{0, 0, 3, 0, 5}));
}

TEST(ConcatTest, ForwardInterleavesAndBackwardSplitsAccumulating) {
  const std::vector<double> a = {1, 2, 3, 4}, b = {5, 6};  // [2, 2], [2, 1]
  std::vector<double> y(6);
  ConcatForward<double>(2, {a.data(), b.data()}, {2, 1}, y.data());
  EXPECT_EQ(y, (std::vector<double>{1, 2, 5, 3, 4, 6}));
  std::vector<double> da(4, 1.0), db(2, 0.0);
  ConcatBackward<double>(2, {da.data(), db.data()}, {2, 1}, y.data());
  EXPECT_EQ(da, (std::vector<double>{2, 3, 4, 5}));
  EXPECT_EQ(db, (std::vector<double>{5, 6}));
}

// Direct NHWC convolution, the definition im2col must reproduce.
std::vector<double> NaiveConv(const Conv2dShape& s, int64_t n, const std::vector<double>& in,
                              const std::vector<double>& w, const std::vector<double>& b) {
  std::vector<double> out(n * s.out_size());
  for (int64_t i = 0; i < n; ++i)
    for (int64_t oy = 0; oy < s.out_h(); ++oy)
      for (int64_t ox = 0; ox < s.out_w(); ++ox)
        for (int64_t oc = 0; oc < s.out_c; ++oc) {
          double acc = b[oc];
          for (int64_t ky = 0; ky < s.kernel; ++ky)
            for (int64_t kx = 0; kx < s.kernel; ++kx)
              for (int64_t ic = 0; ic < s.in_c; ++ic)
                acc += w[((oc * s.kernel + ky) * s.kernel + kx) * s.in_c + ic] *
                       in[i * s.in_size() + ((oy * s.stride + ky) * s.in_w + ox * s.stride + kx) * s.in_c + ic];
          out[((i * s.out_h() + oy) * s.out_w() + ox) * s.out_c + oc] = acc;
        }
  return out;
}

// Big enough for several im2col chunks and more multiply-adds than Conv2d runs serially, so that
// the OpenMP path (per-thread scratch and weight-gradient partial sums) is the one tested.
const Conv2dShape kParallelShape{20, 20, 8, 16, 4, 2};  // -> 9x9x16
constexpr int64_t kParallelN = 100;
static_assert(kParallelN * 81 * 128 * 16 > 2 * kParallelWork, "the parallel path must run");

TEST(Conv2dTest, ForwardMatchesDirectConvolution) {
  Rng rng(2);
  for (const auto& [s, n] : {std::pair{Conv2dShape{11, 13, 3, 5, 4, 2}, int64_t{7}},  // 4x5x5, serial
                             std::pair{kParallelShape, kParallelN}}) {
    const auto in = RandomVector(n * s.in_size(), rng), w = RandomVector(s.weight_size(), rng),
               b = RandomVector(s.out_c, rng);
    std::vector<double> out(n * s.out_size());
    Conv2dForward<double, double>(s, n, in.data(), s.in_size(), 1.0, w.data(), b.data(), out.data(), kFp32Gemm);
    const auto ref = NaiveConv(s, n, in, w, b);
    double max_err = 0;
    for (size_t i = 0; i < ref.size(); ++i) max_err = std::max(max_err, std::abs(ref[i] - out[i]));
    EXPECT_LT(max_err, 1e-12) << "n = " << n;
  }
}

TEST(Conv2dTest, BackwardMatchesFiniteDifferences) {
  Rng rng(3);
  const Conv2dShape s{9, 9, 2, 3, 3, 2};  // -> 4x4x3
  const int64_t n = 2;
  auto in = RandomVector(n * s.in_size(), rng), w = RandomVector(s.weight_size(), rng), b = RandomVector(s.out_c, rng);
  const auto r = RandomVector(n * s.out_size(), rng);
  std::vector<double> out(n * s.out_size());
  auto loss = [&] {
    Conv2dForward<double, double>(s, n, in.data(), s.in_size(), 1.0, w.data(), b.data(), out.data(), kFp32Gemm);
    return Dot(r, out.data());
  };
  std::vector<double> din(in.size(), 0.0), dw(w.size(), 0.0), db(b.size(), 0.0);
  loss();
  Conv2dBackward<double, double>(s, n, in.data(), s.in_size(), 1.0, w.data(), r.data(), dw.data(), db.data(),
                                 din.data(), kFp32Gemm);
  EXPECT_TRUE(GradientMatches("din", CheckGradient(in.data(), in.size(), din.data(), loss)));
  EXPECT_TRUE(GradientMatches("dw", CheckGradient(w.data(), w.size(), dw.data(), loss)));
  EXPECT_TRUE(GradientMatches("db", CheckGradient(b.data(), b.size(), db.data(), loss)));
}

TEST(Conv2dTest, ParallelBackwardEqualsSumOfSerialPerSampleBackwards) {
  Rng rng(4);
  const Conv2dShape& s = kParallelShape;
  const int64_t n = kParallelN;
  const auto in = RandomVector(n * s.in_size(), rng), w = RandomVector(s.weight_size(), rng),
             dout = RandomVector(n * s.out_size(), rng);
  std::vector<double> din(in.size(), 0.0), dw(w.size(), 0.0), db(s.out_c, 0.0);
  Conv2dBackward<double, double>(s, n, in.data(), s.in_size(), 1.0, w.data(), dout.data(), dw.data(), db.data(),
                                 din.data(), kFp32Gemm);
  std::vector<double> din1(in.size(), 0.0), dw1(w.size(), 0.0), db1(s.out_c, 0.0);
  for (int64_t i = 0; i < n; ++i)  // one sample at a time: the serial path
    Conv2dBackward<double, double>(s, 1, in.data() + i * s.in_size(), s.in_size(), 1.0, w.data(),
                                   dout.data() + i * s.out_size(), dw1.data(), db1.data(),
                                   din1.data() + i * s.in_size(), kFp32Gemm);
  double e_in = 0, e_w = 0, e_b = 0;
  for (size_t i = 0; i < din.size(); ++i) e_in = std::max(e_in, std::abs(din[i] - din1[i]));
  for (size_t i = 0; i < dw.size(); ++i) e_w = std::max(e_w, std::abs(dw[i] - dw1[i]));
  for (int64_t i = 0; i < s.out_c; ++i) e_b = std::max(e_b, std::abs(db[i] - db1[i]));
  EXPECT_LT(e_in, 1e-10);
  EXPECT_LT(e_w, 1e-9);
  EXPECT_LT(e_b, 1e-9);
}

TEST(Conv2dTest, Uint8InputIsScaledAndStrided) {
  Rng rng(4);
  const Conv2dShape s{12, 12, 1, 2, 8, 4};  // -> 2x2x2
  const int64_t n = 3, stride = 3 * 144;    // image 1 of a packed [n, 3, 12, 12] observation
  std::vector<uint8_t> obs(n * stride);
  for (auto& v : obs) v = static_cast<uint8_t>(rng.Below(256));
  std::vector<double> in(n * s.in_size());
  for (int64_t i = 0; i < n; ++i)
    for (int64_t j = 0; j < s.in_size(); ++j) in[i * s.in_size() + j] = obs[i * stride + 144 + j] / 255.0;
  auto w = RandomVector(s.weight_size(), rng);
  const auto b = RandomVector(s.out_c, rng);
  std::vector<double> out(n * s.out_size());
  Conv2dForward<double, uint8_t>(s, n, obs.data() + 144, stride, 1.0 / 255, w.data(), b.data(), out.data(), kFp32Gemm);
  const auto ref = NaiveConv(s, n, in, w, b);
  for (size_t i = 0; i < ref.size(); ++i) EXPECT_NEAR(out[i], ref[i], 1e-12);
  // Weight gradient from uint8 input.
  const auto r = RandomVector(n * s.out_size(), rng);
  auto loss = [&] {
    Conv2dForward<double, uint8_t>(s, n, obs.data() + 144, stride, 1.0 / 255, w.data(), b.data(), out.data(), kFp32Gemm);
    return Dot(r, out.data());
  };
  std::vector<double> dw(w.size(), 0.0), db(b.size(), 0.0);
  Conv2dBackward<double, uint8_t>(s, n, obs.data() + 144, stride, 1.0 / 255, w.data(), r.data(), dw.data(),
                                  db.data(), nullptr, kFp32Gemm);
  EXPECT_TRUE(GradientMatches("dw", CheckGradient(w.data(), w.size(), dw.data(), loss)));
}

struct LstmFixture {
  LstmShape s{5, 4};
  int64_t steps = 4, batch = 3;
  std::vector<double> x, h0, c0, wih, whh, bih, bhh;
  std::vector<uint8_t> starts;
  std::vector<double> gates, hp, cp, c, h;
  explicit LstmFixture(Rng& rng) {
    const int64_t N = steps * batch, H = s.hidden;
    x = RandomVector(N * s.in, rng);
    h0 = RandomVector(batch * H, rng);
    c0 = RandomVector(batch * H, rng);
    wih = RandomVector(4 * H * s.in, rng);
    whh = RandomVector(4 * H * H, rng);
    bih = RandomVector(4 * H, rng);
    bhh = RandomVector(4 * H, rng);
    // Sequence 0 runs through, sequence 1 starts an episode at t = 0, sequence 2 at t = 2.
    starts.assign(N, 0);
    starts[0 * batch + 1] = 1;
    starts[2 * batch + 2] = 1;
    gates.resize(N * 4 * H);
    hp.resize(N * H);
    cp.resize(N * H);
    c.resize(N * H);
    h.resize(N * H);
  }
  LstmCache<double> cache() { return {gates.data(), hp.data(), cp.data(), c.data(), h.data()}; }
  void Forward() {
    LstmForward<double>(s, steps, batch, x.data(), starts.data(), h0.data(), c0.data(), wih.data(), whh.data(),
                        bih.data(), bhh.data(), cache(), kFp32Gemm);
  }
};

TEST(LstmTest, SingleStepMatchesTheEquations) {
  Rng rng(5);
  LstmFixture f(rng);
  f.Forward();
  const int64_t H = f.s.hidden, I = f.s.in;
  auto sig = [](double v) { return 1 / (1 + std::exp(-v)); };
  for (int64_t b = 0; b < f.batch; ++b)
    for (int64_t j = 0; j < H; ++j) {
      const double keep = f.starts[b] ? 0 : 1;
      double g[4];
      for (int q = 0; q < 4; ++q) {
        const int64_t row = q * H + j;
        g[q] = f.bih[row] + f.bhh[row];
        for (int64_t k = 0; k < I; ++k) g[q] += f.wih[row * I + k] * f.x[b * I + k];
        for (int64_t k = 0; k < H; ++k) g[q] += f.whh[row * H + k] * keep * f.h0[b * H + k];
      }
      const double c = sig(g[1]) * keep * f.c0[b * H + j] + sig(g[0]) * std::tanh(g[2]);
      EXPECT_NEAR(f.c[b * H + j], c, 1e-12);
      EXPECT_NEAR(f.h[b * H + j], sig(g[3]) * std::tanh(c), 1e-12);
    }
}

TEST(LstmTest, EpisodeStartInsideASequenceForgetsTheState) {
  Rng rng(6);
  LstmFixture f(rng);
  f.Forward();
  // Sequence 2 from t = 2 on must equal a fresh sequence started there from any state.
  LstmFixture g = f;
  const int64_t H = f.s.hidden, I = f.s.in;
  g.steps = 2;
  g.batch = 1;
  g.x.assign(f.x.begin(), f.x.end());
  std::vector<double> x2(2 * I);
  for (int64_t t = 0; t < 2; ++t)
    for (int64_t k = 0; k < I; ++k) x2[t * I + k] = f.x[((t + 2) * f.batch + 2) * I + k];
  g.x = x2;
  g.starts = {1, 0};
  g.h0.assign(H, 123.0);  // garbage that must be ignored
  g.c0.assign(H, -7.0);
  g.Forward();
  for (int64_t t = 0; t < 2; ++t)
    for (int64_t j = 0; j < H; ++j) EXPECT_NEAR(g.h[t * H + j], f.h[((t + 2) * f.batch + 2) * H + j], 1e-12);
}

TEST(LstmTest, BackwardMatchesFiniteDifferences) {
  Rng rng(7);
  LstmFixture f(rng);
  const int64_t N = f.steps * f.batch, H = f.s.hidden;
  const auto r = RandomVector(N * H, rng);
  auto loss = [&] {
    f.Forward();
    return Dot(r, f.h.data());
  };
  loss();
  std::vector<double> dgates(N * 4 * H), dx(f.x.size(), 0.0), dwih(f.wih.size(), 0.0), dwhh(f.whh.size(), 0.0),
      dbih(f.bih.size(), 0.0), dbhh(f.bhh.size(), 0.0), dh0(f.h0.size(), 0.0), dc0(f.c0.size(), 0.0);
  LstmBackward<double>(f.s, f.steps, f.batch, f.x.data(), f.starts.data(), f.wih.data(), f.whh.data(), f.cache(),
                       r.data(), dgates.data(), dx.data(), dwih.data(), dwhh.data(), dbih.data(), dbhh.data(),
                       dh0.data(), dc0.data(), kFp32Gemm);
  EXPECT_TRUE(GradientMatches("dx", CheckGradient(f.x.data(), f.x.size(), dx.data(), loss)));
  EXPECT_TRUE(GradientMatches("dw_ih", CheckGradient(f.wih.data(), f.wih.size(), dwih.data(), loss)));
  EXPECT_TRUE(GradientMatches("dw_hh", CheckGradient(f.whh.data(), f.whh.size(), dwhh.data(), loss)));
  EXPECT_TRUE(GradientMatches("db_ih", CheckGradient(f.bih.data(), f.bih.size(), dbih.data(), loss)));
  EXPECT_TRUE(GradientMatches("db_hh", CheckGradient(f.bhh.data(), f.bhh.size(), dbhh.data(), loss)));
  const auto rh0 = CheckGradient(f.h0.data(), f.h0.size(), dh0.data(), loss);
  const auto rc0 = CheckGradient(f.c0.data(), f.c0.size(), dc0.data(), loss);
  EXPECT_TRUE(GradientMatches("dh0", rh0));
  EXPECT_TRUE(GradientMatches("dc0", rc0));
  // Sequence 1 started an episode at t = 0: its initial state has no influence at all.
  for (int64_t j = 0; j < H; ++j) {
    EXPECT_EQ(dh0[1 * H + j], 0.0);
    EXPECT_EQ(dc0[1 * H + j], 0.0);
    EXPECT_NE(dh0[0 * H + j], 0.0);
  }
}

TEST(CategoricalTest, LogProbEntropyAndBackward) {
  Rng rng(8);
  const int64_t n = 5, a = 6;
  auto logits = RandomVector(n * a, rng, -3, 3);
  logits[7] = 40;  // a large logit must not overflow
  const std::vector<int32_t> actions = {0, 1, 5, 3, 2};
  std::vector<double> lp_all(n * a), logp(n), ent(n);
  LogSoftmax<double>(n, a, logits.data(), lp_all.data());
  CategoricalStats<double>(n, a, lp_all.data(), actions.data(), logp.data(), ent.data());
  for (int64_t i = 0; i < n; ++i) {
    double z = 0;
    for (int64_t j = 0; j < a; ++j) z += std::exp(lp_all[i * a + j]);
    EXPECT_NEAR(z, 1.0, 1e-12);
    EXPECT_GE(ent[i], 0.0);
    EXPECT_LE(ent[i], std::log(6.0) + 1e-12);
  }
  EXPECT_NEAR(logp[1], 0.0, 1e-12);  // row 1 is dominated by logit 40 at action 1
  const auto alpha = RandomVector(n, rng), beta = RandomVector(n, rng);
  auto loss = [&] {
    LogSoftmax<double>(n, a, logits.data(), lp_all.data());
    CategoricalStats<double>(n, a, lp_all.data(), actions.data(), logp.data(), ent.data());
    return Dot(alpha, logp.data()) + Dot(beta, ent.data());
  };
  loss();
  std::vector<double> dlogits(n * a, 0.0);
  CategoricalBackward<double>(n, a, lp_all.data(), actions.data(), alpha.data(), beta.data(), dlogits.data());
  EXPECT_TRUE(GradientMatches("dlogits", CheckGradient(logits.data(), logits.size(), dlogits.data(), loss)));
}

TEST(CategoricalTest, SamplingFollowsTheProbabilities) {
  const std::vector<double> p = {0.1, 0.0, 0.6, 0.3};
  std::vector<double> lp(4);
  for (int j = 0; j < 4; ++j) lp[j] = std::log(p[j]);
  Rng rng(9);
  std::vector<int> counts(4, 0);
  const int draws = 200000;
  for (int i = 0; i < draws; ++i) ++counts[SampleCategorical<double>(lp.data(), 4, rng)];
  EXPECT_EQ(counts[1], 0);
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(counts[j] / double(draws), p[j], 0.005) << "action " << j;
  EXPECT_EQ(ArgmaxCategorical<double>(lp.data(), 4), 2);
}

TEST(MlpHeadTest, BackwardMatchesFiniteDifferences) {
  Rng rng(10);
  const MlpHeadShape s{6, 5, 3};
  const int64_t n = 4;
  auto x = RandomVector(n * s.in, rng), w1 = RandomVector(s.hidden * s.in, rng), b1 = RandomVector(s.hidden, rng),
       w2 = RandomVector(s.out * s.hidden, rng), b2 = RandomVector(s.out, rng);
  const auto r = RandomVector(n * s.out, rng);
  std::vector<double> hidden(n * s.hidden), y(n * s.out), dhidden(n * s.hidden);
  auto loss = [&] {
    MlpHeadForward<double>(s, n, x.data(), w1.data(), b1.data(), w2.data(), b2.data(), hidden.data(), y.data(), kFp32Gemm);
    return Dot(r, y.data());
  };
  loss();
  std::vector<double> dx(x.size(), 0.0), dw1(w1.size(), 0.0), db1(b1.size(), 0.0), dw2(w2.size(), 0.0),
      db2(b2.size(), 0.0);
  MlpHeadBackward<double>(s, n, x.data(), w1.data(), w2.data(), hidden.data(), r.data(), dhidden.data(), dx.data(),
                          dw1.data(), db1.data(), dw2.data(), db2.data(), kFp32Gemm);
  EXPECT_TRUE(GradientMatches("dx", CheckGradient(x.data(), x.size(), dx.data(), loss)));
  EXPECT_TRUE(GradientMatches("dw1", CheckGradient(w1.data(), w1.size(), dw1.data(), loss)));
  EXPECT_TRUE(GradientMatches("db1", CheckGradient(b1.data(), b1.size(), db1.data(), loss)));
  EXPECT_TRUE(GradientMatches("dw2", CheckGradient(w2.data(), w2.size(), dw2.data(), loss)));
  EXPECT_TRUE(GradientMatches("db2", CheckGradient(b2.data(), b2.size(), db2.data(), loss)));
}

}  // namespace
}  // namespace qs::nn
