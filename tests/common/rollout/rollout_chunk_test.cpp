// The chunk contract both roles share (common/rollout): a batch row made into a RolloutChunk, checked
// and copied back into a batch row is byte-equal to the row it came from, raw and zstd-compressed;
// a chunk of another run or shape is refused by CheckChunk with its problem named.
#include "common/rollout/rollout_chunk.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "common/rollout/obs_codec.h"
#include "common/rollout/rollout_batch.h"

namespace qs {
namespace {

constexpr int64_t kEnvs = 3, kSteps = 8, kImage = 12, kVector = 9, kHidden = 4, kActions = 6;

// Every field of every row filled from a seeded stream: a copy that dropped or moved any byte shows.
RolloutBatch RandomBatch(uint32_t seed) {
  RolloutBatch b;
  b.Allocate(kEnvs, kSteps, kSteps, kImage, kVector, kHidden);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  // Images of a few grey levels, as the depth and entropy maps are: what zstd compresses.
  for (auto& x : b.obs) x = static_cast<uint8_t>(rng() % 4 * 60);
  for (auto& x : b.action_vec) x = u(rng);
  for (size_t i = 0; i < b.actions.size(); ++i) {
    b.actions[i] = static_cast<int32_t>(rng() % kActions);
    b.logp[i] = -std::abs(u(rng));
    b.values[i] = u(rng);
    b.rewards[i] = u(rng);
    b.episode_start[i] = rng() % 5 == 0;
    b.terminated[i] = rng() % 7 == 0;
    b.truncated[i] = !b.terminated[i] && rng() % 9 == 0;
    b.truncation_value[i] = b.truncated[i] ? u(rng) : 0.0f;
  }
  for (auto& x : b.bootstrap_value) x = u(rng);
  for (auto& x : b.seq_h) x = u(rng);
  for (auto& x : b.seq_c) x = u(rng);
  return b;
}

// Row ra of a against row rb of b, per_row elements each.
template <typename T>
bool RowEqual(const std::vector<T>& a, int64_t ra, const std::vector<T>& b, int64_t rb, int64_t per_row) {
  return std::memcmp(a.data() + ra * per_row, b.data() + rb * per_row, sizeof(T) * per_row) == 0;
}

void ExpectRowsEqual(const RolloutBatch& a, int64_t ra, const RolloutBatch& b, int64_t rb) {
  const int64_t T = kSteps;
  EXPECT_TRUE(RowEqual(a.obs, ra, b.obs, rb, T * a.obs_size())) << "obs";
  EXPECT_TRUE(RowEqual(a.action_vec, ra, b.action_vec, rb, T * kVector)) << "action_vec";
  EXPECT_TRUE(RowEqual(a.actions, ra, b.actions, rb, T)) << "actions";
  EXPECT_TRUE(RowEqual(a.logp, ra, b.logp, rb, T)) << "logp";
  EXPECT_TRUE(RowEqual(a.values, ra, b.values, rb, T)) << "values";
  EXPECT_TRUE(RowEqual(a.rewards, ra, b.rewards, rb, T)) << "rewards";
  EXPECT_TRUE(RowEqual(a.episode_start, ra, b.episode_start, rb, T)) << "episode_start";
  EXPECT_TRUE(RowEqual(a.terminated, ra, b.terminated, rb, T)) << "terminated";
  EXPECT_TRUE(RowEqual(a.truncated, ra, b.truncated, rb, T)) << "truncated";
  EXPECT_TRUE(RowEqual(a.truncation_value, ra, b.truncation_value, rb, T)) << "truncation_value";
  EXPECT_TRUE(RowEqual(a.bootstrap_value, ra, b.bootstrap_value, rb, 1)) << "bootstrap_value";
  EXPECT_TRUE(RowEqual(a.seq_h, ra, b.seq_h, rb, kHidden)) << "seq_h";  // one sequence per row: T == seq_len
  EXPECT_TRUE(RowEqual(a.seq_c, ra, b.seq_c, rb, kHidden)) << "seq_c";
}

class ChunkRoundTrip : public ::testing::TestWithParam<ObsCodec> {};

TEST_P(ChunkRoundTrip, BatchRowToChunkToBatchRowIsByteEqual) {
  const RolloutBatch src = RandomBatch(7);
  RolloutBatch dst;
  dst.Allocate(kEnvs, kSteps, kSteps, kImage, kVector, kHidden);
  const ChunkShape shape{"run", kSteps, kImage, kVector, kHidden, kActions};
  for (int64_t e = 0; e < kEnvs; ++e) {
    RolloutChunk chunk;
    ChunkFromBatchRow(src, e, ObsEncoding{GetParam(), 1}, &chunk);
    chunk.set_run_id("run");
    std::string detail;
    ASSERT_EQ(CheckChunk(chunk, shape, &detail), ChunkProblem::kNone) << detail;
    // Rows land where the learner puts them, not where they came from: env e into row kEnvs-1-e.
    ASSERT_EQ(CopyChunkToBatchRow(chunk, kEnvs - 1 - e, &dst), ChunkProblem::kNone);
  }
  for (int64_t e = 0; e < kEnvs; ++e) {
    SCOPED_TRACE("env " + std::to_string(e));
    ExpectRowsEqual(src, e, dst, kEnvs - 1 - e);
  }
  std::string detail;
  EXPECT_EQ(CheckRolloutBatch(dst, kActions, &detail), BatchProblem::kNone) << detail;
}

INSTANTIATE_TEST_SUITE_P(Codecs, ChunkRoundTrip, ::testing::Values(OBS_RAW, OBS_ZSTD));

TEST(ChunkRoundTrip, ZstdChunksAreSmallerThanRawOnes) {
  const RolloutBatch src = RandomBatch(3);
  RolloutChunk raw, packed;
  ChunkFromBatchRow(src, 0, ObsEncoding{OBS_RAW, 1}, &raw);
  ChunkFromBatchRow(src, 0, ObsEncoding{OBS_ZSTD, 1}, &packed);
  EXPECT_LT(packed.ByteSizeLong(), raw.ByteSizeLong());
}

TEST(ChunkRoundTrip, AChunkOfAnotherRunOrShapeIsRefusedWithItsProblem) {
  const RolloutBatch src = RandomBatch(5);
  RolloutChunk chunk;
  ChunkFromBatchRow(src, 0, ObsEncoding{}, &chunk);
  chunk.set_run_id("other");
  std::string detail;
  EXPECT_EQ(CheckChunk(chunk, ChunkShape{"run", kSteps, kImage, kVector, kHidden, kActions}, &detail),
            ChunkProblem::kWrongRun);
  chunk.set_run_id("run");
  EXPECT_EQ(CheckChunk(chunk, ChunkShape{"run", kSteps, kImage + 1, kVector, kHidden, kActions}, &detail),
            ChunkProblem::kBadShape);
  EXPECT_FALSE(detail.empty());
  // A batch with an action out of range is refused by the batch check, named.
  RolloutBatch bad = src;
  bad.actions[5] = kActions;
  EXPECT_EQ(CheckRolloutBatch(bad, kActions, &detail), BatchProblem::kBadValue);
  EXPECT_NE(detail.find("actions[5]"), std::string::npos) << detail;
  bad = src;
  bad.rewards[2] = std::nanf("");
  EXPECT_EQ(CheckRolloutBatch(bad, kActions, &detail), BatchProblem::kNonFinite);
  EXPECT_NE(detail.find("rewards[2]"), std::string::npos) << detail;
}

}  // namespace
}  // namespace qs
