// Adam, gradient clipping and the learning-rate schedule against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "learner/optim/adam.h"
#include "learner/optim/grad_clip.h"
#include "learner/optim/schedule.h"

namespace qs {
namespace {

TEST(AdamTest, FirstStepsMoveByTheLearningRate) {
  // With bias correction, a constant gradient moves a parameter by lr / (1 + eps / |g|) per step.
  Adam adam(2, AdamConfig{0.9f, 0.999f, 1e-5f});
  std::vector<float> p = {1.0f, -1.0f};
  const std::vector<float> g = {1.0f, -2.0f};
  adam.Step(p.data(), g.data(), 0.1f);
  EXPECT_NEAR(p[0], 1.0f - 0.1f / (1 + 1e-5f), 1e-6);
  EXPECT_NEAR(p[1], -1.0f + 0.1f * 2 / (2 + 1e-5f), 1e-6);
  EXPECT_NEAR(adam.m()[0], 0.1f, 1e-7);
  EXPECT_NEAR(adam.v()[1], 0.004f, 1e-7);
  adam.Step(p.data(), g.data(), 0.1f);
  EXPECT_NEAR(p[0], 1.0f - 0.2f / (1 + 1e-5f), 1e-6);
  EXPECT_EQ(adam.step(), 2);
}

TEST(AdamTest, MomentumCarriesAfterTheGradientFlips) {
  Adam adam(1, AdamConfig{});
  float p = 0;
  const float up = 1, down = -1;
  adam.Step(&p, &up, 1.0f);
  adam.Step(&p, &down, 1.0f);
  // m = 0.09 - 0.1 = -0.01 -> m̂ = -0.01/0.19; v = 0.001999 -> v̂ = 1: step +0.0526.
  EXPECT_NEAR(p, -1.0 + 0.01 / 0.19, 3e-5);
}

TEST(GradClipTest, ScalesOnlyAboveTheLimit) {
  std::vector<float> g = {3, 4};
  EXPECT_DOUBLE_EQ(ClipGradNorm(g.data(), 2, 0.5), 5.0);
  EXPECT_NEAR(g[0], 0.3f, 1e-6);
  EXPECT_NEAR(g[1], 0.4f, 1e-6);
  std::vector<float> small = {0.1f, 0.2f};
  ClipGradNorm(small.data(), 2, 0.5);
  EXPECT_EQ(small[0], 0.1f);
  std::vector<float> bad = {1.0f, std::nanf("")};
  EXPECT_FALSE(std::isfinite(ClipGradNorm(bad.data(), 2, 0.5)));
  EXPECT_EQ(bad[0], 1.0f);
}

// The norm must not depend on where the gradients lie in memory: a restored learner's buffers
// are elsewhere than the uninterrupted one's, and its clip must use the same bits
// (CheckpointStoreTest). A vectorised reduction that aligned its lanes to the pointer would not.
TEST(GradClipTest, NormIsTheSameBitsAtEveryAlignment) {
  const int64_t n = 100003;
  std::vector<float> base(n);
  uint64_t x = 88172645463325252ull;
  for (auto& v : base) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    v = static_cast<float>(static_cast<double>(x >> 11) / 9007199254740992.0 - 0.5) * 1e-3f;
  }
  std::vector<float> buf(n + 64);
  double first = 0;
  for (int offset = 0; offset < 32; ++offset) {
    std::copy(base.begin(), base.end(), buf.begin() + offset);
    const double norm = GlobalNorm(buf.data() + offset, n);
    if (offset == 0) first = norm;
    EXPECT_EQ(std::memcmp(&norm, &first, sizeof norm), 0) << "offset " << offset << ": " << norm << " vs " << first;
  }
}

TEST(ScheduleTest, DropsAfterTheConfiguredSteps) {
  const StepSchedule s;
  EXPECT_FLOAT_EQ(s.At(0), 2.5e-4f);
  EXPECT_FLOAT_EQ(s.At(2499999), 2.5e-4f);
  EXPECT_FLOAT_EQ(s.At(2500000), 1.0e-4f);
}

}  // namespace
}  // namespace qs
