// ChunkIntake, in one process: what it accepts into the batch, what it drops and under which
// reason, the lag statistics, and the batch rows being exactly the accepted chunks.
#include "learner/service/chunk_intake.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/rollout/rollout_batch.h"
#include "common/rollout/rollout_chunk.h"
#include "tests/rollout_payloads.h"

namespace qs {
namespace {

constexpr int64_t kSteps = 4, kImage = 8, kV = 9, kH = 3, kA = 6;

ChunkShape Shape() { return {"run-a", kSteps, kImage, kV, kH, kA}; }

// A valid chunk of run-a from (actor, env), its content marked by `mark`.
RolloutChunk Chunk(uint32_t actor, uint32_t env, uint64_t index, uint64_t version, uint8_t mark = 1,
                   const ObsEncoding& encoding = ObsEncoding{}) {
  RolloutBatch b;
  b.Allocate(1, kSteps, kSteps, kImage, kV, kH);
  std::fill(b.obs.begin(), b.obs.end(), mark);
  for (int64_t t = 0; t < kSteps; ++t) b.actions[t] = static_cast<int32_t>(t % kA);
  RolloutChunk c;
  ChunkFromBatchRow(b, 0, encoding, &c);
  c.set_run_id("run-a");
  c.set_actor_id(actor);
  c.set_env_id(env);
  c.set_chunk_index(index);
  c.set_policy_version(version);
  return c;
}

TEST(ChunkIntakeTest, FillsTheBatchRowByRowUntilFull) {
  ChunkIntake in(Shape(), 3, 1, true);
  EXPECT_EQ(in.needed(), 3);
  EXPECT_TRUE(in.Offer(Chunk(0, 0, 0, 5, 10), 5, "a0"));
  EXPECT_TRUE(in.Offer(Chunk(0, 1, 0, 5, 20), 5, "a0"));
  EXPECT_FALSE(in.full());
  EXPECT_TRUE(in.Offer(Chunk(1, 0, 0, 4, 30), 5, "a1"));
  EXPECT_TRUE(in.full());
  EXPECT_EQ(in.needed(), 0);
  // Rows hold the accepted chunks in order.
  const RolloutBatch& b = in.batch();
  EXPECT_EQ(b.obs_at(0, 0)[0], 10);
  EXPECT_EQ(b.obs_at(1, 0)[0], 20);
  EXPECT_EQ(b.obs_at(2, 0)[0], 30);
  EXPECT_FLOAT_EQ(in.mean_lag(), 1.0f / 3.0f);
  EXPECT_EQ(in.max_lag(), 1u);
  EXPECT_EQ(in.DescribeSources(), "actor 0: 2 chunks v5..v5; actor 1: 1 chunks v4..v4");
  // A full batch takes nothing more, and says so.
  EXPECT_FALSE(in.Offer(Chunk(1, 1, 0, 5), 5, "a1"));
  in.StartNextBatch();
  EXPECT_EQ(in.filled(), 0);
  EXPECT_EQ(in.mean_lag(), 0.0f);
  EXPECT_EQ(in.DescribeSources(), "");
}

TEST(ChunkIntakeTest, CountsEachRefusalUnderItsReason) {
  ChunkIntake in(Shape(), 8, 1, true);
  RolloutChunk wrong_run = Chunk(0, 0, 0, 3);
  wrong_run.set_run_id("run-b");
  RolloutChunk bad_shape = Chunk(0, 0, 0, 3);
  bad_shape.set_obs_size(16);
  RolloutChunk non_finite = Chunk(0, 0, 0, 3);
  non_finite.set_rewards(1, std::numeric_limits<float>::quiet_NaN());
  RolloutChunk bad_value = Chunk(0, 0, 0, 3);
  bad_value.set_actions(0, 7);
  for (const RolloutChunk* c : {&wrong_run, &bad_shape, &non_finite, &bad_value}) EXPECT_FALSE(in.Offer(*c, 3, "x"));
  EXPECT_EQ(in.dropped().wrong_run(), 1u);
  EXPECT_EQ(in.dropped().bad_shape(), 1u);
  EXPECT_EQ(in.dropped().non_finite(), 1u);
  EXPECT_EQ(in.dropped().bad_value(), 1u);
  EXPECT_EQ(in.filled(), 0);
  EXPECT_EQ(in.dropped().stale(), 0u);
  EXPECT_EQ(in.dropped().lost(), 0u);
}

TEST(ChunkIntakeTest, DropsChunksOlderThanTheLagOrFromTheFuture) {
  ChunkIntake in(Shape(), 8, 1, true);
  EXPECT_TRUE(in.Offer(Chunk(0, 0, 0, 9), 10, "a"));   // lag 1: allowed
  EXPECT_FALSE(in.Offer(Chunk(0, 0, 1, 8), 10, "a"));  // lag 2
  EXPECT_FALSE(in.Offer(Chunk(0, 0, 2, 11), 10, "a"));  // a version the learner never had
  EXPECT_EQ(in.dropped().stale(), 2u);
  EXPECT_EQ(in.filled(), 1);
  // Replayed experience (lag filter off) keeps the versions of the run that made it.
  ChunkIntake replay(Shape(), 8, 1, false);
  EXPECT_TRUE(replay.Offer(Chunk(0, 0, 0, 200), 0, "replay"));
  EXPECT_EQ(replay.max_lag(), 0u);
  EXPECT_EQ(replay.dropped().stale(), 0u);
}

TEST(ChunkIntakeTest, GapsInAnEnvsChunkIndicesCountAsLost) {
  ChunkIntake in(Shape(), 8, 1, true);
  EXPECT_TRUE(in.Offer(Chunk(0, 0, 0, 1), 1, "a"));
  EXPECT_TRUE(in.Offer(Chunk(0, 0, 3, 1), 1, "a"));  // 1 and 2 never arrived
  EXPECT_TRUE(in.Offer(Chunk(0, 1, 0, 1), 1, "a"));  // another env has its own sequence
  EXPECT_TRUE(in.Offer(Chunk(1, 0, 0, 1), 1, "b"));  // and another actor
  EXPECT_EQ(in.dropped().lost(), 2u);
  // The counters carry on across batches; so do the expected indices.
  in.StartNextBatch();
  EXPECT_TRUE(in.Offer(Chunk(0, 0, 5, 1), 1, "a"));
  EXPECT_EQ(in.dropped().lost(), 3u);
}

// zstd chunks (transport.obs_codec "zstd") decode straight into their row, byte for byte, beside
// raw ones (what chunks written before compression are).
TEST(ChunkIntakeTest, ZstdChunksDecodeIntoTheirRowExactly) {
  ChunkIntake in(Shape(), 2, 1, true);
  const RolloutChunk z = Chunk(0, 0, 0, 5, 42, ObsEncoding{OBS_ZSTD, 1});
  EXPECT_EQ(z.obs_codec(), OBS_ZSTD);
  EXPECT_LT(z.observations().size(), static_cast<size_t>(kSteps * 3 * kImage * kImage));  // it compressed
  EXPECT_TRUE(in.Offer(z, 5, "a0"));
  EXPECT_TRUE(in.Offer(Chunk(0, 1, 0, 5, 7), 5, "a0"));
  const RolloutBatch& b = in.batch();
  EXPECT_TRUE(std::all_of(b.obs_at(0, 0), b.obs_at(1, 0), [](uint8_t v) { return v == 42; }));
  EXPECT_TRUE(std::all_of(b.obs_at(1, 0), b.obs.data() + b.obs.size(), [](uint8_t v) { return v == 7; }));
}

// A hostile payload is refused under its own reason, before anything is decoded past the shape,
// and takes no row: the next good chunk fills row 0.
TEST(ChunkIntakeTest, HostilePayloadsAreCountedEachUnderItsReason) {
  const size_t bytes = kSteps * 3 * kImage * kImage;
  ChunkIntake in(Shape(), 1, 1, true);
  auto offer = [&](const std::string& payload) {
    RolloutChunk c = Chunk(0, 0, 0, 5, 9, ObsEncoding{OBS_ZSTD, 1});
    *c.mutable_observations() = payload;
    return in.Offer(c, 5, "hostile");
  };
  EXPECT_FALSE(offer("not a zstd frame at all"));
  std::string truncated = Chunk(0, 0, 0, 5, 9, ObsEncoding{OBS_ZSTD, 1}).observations();
  truncated.resize(truncated.size() - 3);
  EXPECT_FALSE(offer(truncated));
  EXPECT_EQ(in.dropped().corrupt_payload(), 2u);
  std::vector<uint8_t> fewer(bytes - 1, 9);
  std::string short_frame;
  EncodeObservations(fewer.data(), fewer.size(), ObsEncoding{OBS_ZSTD, 1}, &short_frame);
  EXPECT_FALSE(offer(short_frame));
  EXPECT_EQ(in.dropped().payload_size(), 1u);
  std::vector<uint8_t> more(bytes + 1, 9);
  std::string long_frame;
  EncodeObservations(more.data(), more.size(), ObsEncoding{OBS_ZSTD, 1}, &long_frame);
  EXPECT_FALSE(offer(long_frame));
  EXPECT_FALSE(offer(testing::ZstdFrameClaiming(1 << 17, uint64_t{1} << 40)));  // "4 GB"
  EXPECT_EQ(in.dropped().payload_claim(), 2u);
  EXPECT_EQ(in.filled(), 0);
  EXPECT_TRUE(in.Offer(Chunk(0, 0, 0, 5, 9, ObsEncoding{OBS_ZSTD, 1}), 5, "a0"));
  EXPECT_EQ(in.dropped().corrupt_payload() + in.dropped().payload_size() + in.dropped().payload_claim(), 5u);
}

// The decoder never writes past the destination, whatever a frame says: a frame whose header
// claims fewer bytes than it holds, decoded into a buffer of the claimed size.
TEST(ObsCodecTest, DecodingStopsAtTheDestinationsEnd) {
  std::vector<uint8_t> src(1 << 17, 5), dst(1000 + 16, 0xAB);
  const std::string lying = testing::ZstdFrameClaiming(src.size(), 1000);
  EXPECT_EQ(CheckPayloadClaim(OBS_ZSTD, lying, 1000), PayloadProblem::kNone);  // the header agrees...
  EXPECT_NE(DecodeObservations(OBS_ZSTD, lying, dst.data(), 1000), PayloadProblem::kNone);  // ...the data does not
  EXPECT_TRUE(std::all_of(dst.begin() + 1000, dst.end(), [](uint8_t v) { return v == 0xAB; }));
  // Raw payloads: exactly the size, or refused.
  EXPECT_EQ(CheckPayloadClaim(OBS_RAW, std::string(999, 'x'), 1000), PayloadProblem::kSize);
  EXPECT_EQ(DecodeObservations(OBS_RAW, std::string(1000, 'x'), dst.data(), 1000), PayloadProblem::kNone);
}

}  // namespace
}  // namespace qs
