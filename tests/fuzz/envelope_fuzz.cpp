// What a reader does with every sample off the network: the envelope in place
// (ParseEnvelopeCdr), its payload as each topic's message, and for a chunk the learner's check
// and the copy into its batch (CheckChunk, CopyChunkToBatchRow). The shape is the tiny network
// of the integration tests, so that inputs can pass the check with a few kB.
#include <cstddef>
#include <cstdint>

#include "common/transport/envelope_cdr.h"
#include "common/rollout/rollout_chunk.h"
#include "proto/config.pb.h"
#include "proto/episode.pb.h"
#include "proto/metrics.pb.h"
#include "proto/status.pb.h"
#include "proto/weights.pb.h"

namespace {

constexpr int64_t kSteps = 4, kImage = 36, kVector = 9, kHidden = 4, kActions = 6;

void ParseAll(const uint8_t* data, size_t size) {
  const int n = static_cast<int>(size);
  qs::RolloutChunk chunk;
  if (chunk.ParseFromArray(data, n)) {
    const qs::ChunkShape shape{"fuzz", kSteps, kImage, kVector, kHidden, kActions};
    if (qs::CheckChunk(chunk, shape, nullptr) == qs::ChunkProblem::kNone) {
      static qs::RolloutBatch* batch = [] {
        auto* b = new qs::RolloutBatch;
        b->Allocate(2, kSteps, kSteps, kImage, kVector, kHidden);
        return b;
      }();
      // Any problem of the payload is a result, not a crash: what the fuzzer looks for is the latter.
      (void)qs::CopyChunkToBatchRow(chunk, 1, batch);
    }
  }
  qs::PolicyWeights weights;
  (void)weights.ParseFromArray(data, n);
  qs::RunConfig run;
  (void)run.ParseFromArray(data, n);
  qs::EpisodeSummary episode;
  (void)episode.ParseFromArray(data, n);
  qs::Heartbeat beat;
  (void)beat.ParseFromArray(data, n);
  qs::TrainingMetrics metrics;
  (void)metrics.ParseFromArray(data, n);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  qs::EnvelopeView view;
  if (qs::ParseEnvelopeCdr(data, size, &view)) {
    // Touch every byte the view claims, so ASan sees any read past the input.
    uint8_t sum = 0;
    for (char c : view.source) sum ^= static_cast<uint8_t>(c);
    for (size_t i = 0; i < view.size; ++i) sum ^= view.data[i];
    volatile uint8_t sink = sum;  // keeps the reads
    (void)sink;
    ParseAll(view.data, view.size);
  }
  ParseAll(data, size);  // the payload alone, as the record files hold it
  return 0;
}
