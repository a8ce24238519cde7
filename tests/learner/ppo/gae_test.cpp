// GAE against values worked out by hand (γ = λ = 0.5 keeps the arithmetic exact).
#include "learner/ppo/gae.h"

#include <gtest/gtest.h>

namespace qs {
namespace {

TEST(GaeTest, TerminationTruncationAndBootstrapByHand) {
  RolloutBatch b;
  b.Allocate(2, 4, 2, 36, 9, 4);
  // Env 0: terminated at t = 1, truncated at t = 3 with V(final obs) = 10.
  b.values = {1, 2, 3, 4, /* env 1 */ 0, 0, 0, 0};
  b.rewards = {1, 1, 1, 1, /* env 1 */ 0, 0, 0, 1};
  b.terminated[1] = 1;
  b.truncated[3] = 1;
  b.truncation_value[3] = 10;
  b.bootstrap_value = {99, 8};  // env 0's last step ended its episode: 99 must not be used
  const Advantages a = ComputeGae(b, 0.5, 0.5);
  // t=3: δ = 1 + 0.5·10 - 4 = 2 (truncated: bootstrap from V(final), chain cut).
  // t=2: δ = 1 + 0.5·4 - 3 = 0, A = 0 + 0.25·2 = 0.5.
  // t=1: terminated, δ = 1 - 2 = -1.
  // t=0: δ = 1 + 0.5·2 - 1 = 1, A = 1 + 0.25·(-1) = 0.75.
  const std::vector<float> adv0 = {0.75f, -1.0f, 0.5f, 2.0f};
  const std::vector<float> ret0 = {1.75f, 1.0f, 3.5f, 6.0f};
  // Env 1: no episode end, bootstrap V = 8: A_3 = 1 + 4 = 5, then 5·0.25^k.
  const std::vector<float> adv1 = {0.078125f, 0.3125f, 1.25f, 5.0f};
  for (int t = 0; t < 4; ++t) {
    EXPECT_FLOAT_EQ(a.advantages[t], adv0[t]) << "t " << t;
    EXPECT_FLOAT_EQ(a.returns[t], ret0[t]) << "t " << t;
    EXPECT_FLOAT_EQ(a.advantages[4 + t], adv1[t]) << "t " << t;
    EXPECT_FLOAT_EQ(a.returns[4 + t], adv1[t]);  // values are 0
  }
}

TEST(GaeTest, TruncationDiffersFromTerminationOnlyByTheBootstrap) {
  RolloutBatch b;
  b.Allocate(1, 2, 1, 36, 9, 4);
  b.values = {0.5f, 0.5f};
  b.rewards = {0.0f, 1.0f};
  b.truncation_value[1] = 2.0f;
  b.terminated[1] = 1;
  const float term = ComputeGae(b, 0.99, 0.95).advantages[1];
  b.terminated[1] = 0;
  b.truncated[1] = 1;
  const float trunc = ComputeGae(b, 0.99, 0.95).advantages[1];
  EXPECT_FLOAT_EQ(term, 0.5f);
  EXPECT_FLOAT_EQ(trunc - term, 0.99f * 2.0f);
}

}  // namespace
}  // namespace qs
