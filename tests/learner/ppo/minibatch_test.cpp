// Sequence shuffling and the time-major gather.
#include "learner/ppo/minibatch.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

namespace qs {
namespace {

TEST(MinibatchTest, ShuffleIsAPermutationCutIntoGroups) {
  Rng rng(1);
  const auto groups = ShuffleSequences(10, 4, rng);
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_EQ(groups[0].size(), 4u);
  EXPECT_EQ(groups[2].size(), 2u);
  std::set<int64_t> all;
  for (const auto& g : groups) all.insert(g.begin(), g.end());
  EXPECT_EQ(all.size(), 10u);
  EXPECT_EQ(*all.rbegin(), 9);
  Rng again(1);
  EXPECT_EQ(ShuffleSequences(10, 4, again), groups);  // reproducible from the seed
  Rng other(2);
  EXPECT_NE(ShuffleSequences(10, 4, other), groups);
}

TEST(MinibatchTest, GatherIsTimeMajorWithTheStoredInitialStates) {
  RolloutBatch b;
  const int64_t E = 2, T = 6, L = 3, S = 36, V = 9, H = 2;
  b.Allocate(E, T, L, S, V, H);
  for (int64_t e = 0; e < E; ++e)
    for (int64_t t = 0; t < T; ++t) {
      const int64_t r = b.row(e, t);
      b.obs_at(e, t)[0] = static_cast<uint8_t>(10 * e + t);
      b.obs_at(e, t)[2 * S * S] = static_cast<uint8_t>(100 + 10 * e + t);  // global map's first pixel
      b.action_vec[r * V + 8] = static_cast<float>(r);
      b.actions[r] = static_cast<int32_t>(r % 6);
      b.logp[r] = -static_cast<float>(r);
      b.episode_start[r] = (t == 4);
    }
  for (int64_t s = 0; s < b.num_sequences(); ++s)
    for (int64_t j = 0; j < H; ++j) {
      b.seq_h[s * H + j] = static_cast<float>(s);
      b.seq_c[s * H + j] = -static_cast<float>(s);
    }
  Advantages adv;
  adv.advantages.resize(E * T);
  adv.returns.resize(E * T);
  for (int64_t r = 0; r < E * T; ++r) adv.advantages[r] = 0.5f * r;
  Minibatch mb;
  // Sequence 3 = env 1, steps 3..5; sequence 0 = env 0, steps 0..2.
  GatherMinibatch(b, adv, {3, 0}, &mb);
  ASSERT_EQ(mb.steps, L);
  ASSERT_EQ(mb.batch, 2);
  for (int64_t t = 0; t < L; ++t) {
    const int64_t r1 = b.row(1, 3 + t), r0 = b.row(0, t);
    EXPECT_EQ(mb.obs[(t * 2 + 0) * 3 * S * S], 10 + 3 + t);
    EXPECT_EQ(mb.obs[(t * 2 + 0) * 3 * S * S + 2 * S * S], 100 + 10 + 3 + t);
    EXPECT_EQ(mb.obs[(t * 2 + 1) * 3 * S * S], t);
    EXPECT_EQ(mb.action_vec[(t * 2 + 0) * V + 8], static_cast<float>(r1));
    EXPECT_EQ(mb.actions[t * 2 + 1], r0 % 6);
    EXPECT_EQ(mb.old_logp[t * 2 + 0], -static_cast<float>(r1));
    EXPECT_EQ(mb.advantages[t * 2 + 1], 0.5f * r0);
    EXPECT_EQ(mb.episode_start[t * 2 + 0], t == 1);  // env 1's step 4
  }
  EXPECT_EQ(mb.h0[0], 3.0f);
  EXPECT_EQ(mb.c0[H], -0.0f);
  EXPECT_EQ(mb.h0[H], 0.0f);
}

}  // namespace
}  // namespace qs
