// Adam, gradient clipping and the learning-rate schedule against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>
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

TEST(ScheduleTest, DropsAfterTheConfiguredSteps) {
  const StepSchedule s;
  EXPECT_FLOAT_EQ(s.At(0), 2.5e-4f);
  EXPECT_FLOAT_EQ(s.At(2499999), 2.5e-4f);
  EXPECT_FLOAT_EQ(s.At(2500000), 1.0e-4f);
}

}  // namespace
}  // namespace qs
