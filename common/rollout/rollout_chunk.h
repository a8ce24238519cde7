// RolloutChunk (proto/rollout.proto) <-> RolloutBatch rows, and the learner's check of chunks.
//
// A chunk is L consecutive steps of one env: exactly one row of a RolloutBatch whose steps and
// seq_len are both L. The actor collects a K x L batch and publishes one chunk per row; the
// learner validates each chunk and copies accepted ones into the rows of its own batch
// (chunks_per_batch x L), computing GAE per row with the chunk's bootstrap value.
#pragma once

#include <cstdint>
#include <string>

#include "common/config/config_fwd.h"
#include "common/rollout/obs_codec.h"
#include "common/rollout/rollout_batch.h"
#include "proto/rollout.pb.h"

namespace qs {

// Why the learner refused a chunk (counted per reason in TrainingMetrics.dropped).
enum class ChunkProblem {
  kNone, kWrongRun, kBadShape, kNonFinite, kBadValue,
  kCorruptPayload, kPayloadSize, kPayloadClaim,  // the observations' payload (obs_codec.h)
};
const char* ChunkProblemName(ChunkProblem p);

// The shape every accepted chunk must have (the learner's network and run).
struct ChunkShape {
  std::string run_id;
  int64_t steps = 0;               // L
  int64_t image_size = 0;          // S
  int64_t action_vector_size = 0;  // V
  int64_t hidden = 0;              // H
  int64_t n_actions = 0;
  int64_t channels = 3;            // C: the images the network reads (ObservationInputs::channels)
};

// The shape of the chunks of a run (its run id, seq_len and network; ConfigError for a bad network).
ChunkShape ChunkShapeOf(const RunConfig& cfg);

// Row e of batch (batch.steps == batch.seq_len) as a chunk, its observations encoded once as
// `encoding` says; the caller sets ids and version.
void ChunkFromBatchRow(const RolloutBatch& batch, int64_t e, const ObsEncoding& encoding, RolloutChunk* chunk);

// kNone if the chunk can be trained on as far as its header, fields and payload claim tell;
// otherwise the first problem, with detail (for logs). Decodes nothing.
[[nodiscard]] ChunkProblem CheckChunk(const RolloutChunk& chunk, const ChunkShape& shape, std::string* detail);

// Copies a chunk that passed CheckChunk into row `row` of batch (Allocate()d with steps and
// seq_len equal to the chunk's L), decoding its observations straight into the row. A payload
// that fails to decode returns its problem (the row is then partly written and must not be used).
[[nodiscard]] ChunkProblem CopyChunkToBatchRow(const RolloutChunk& chunk, int64_t row, RolloutBatch* batch);

// The chunk's observations [L, C, S, S] decoded into *out (replay; CheckChunk's shapes assumed).
[[nodiscard]] ChunkProblem DecodeChunkObservations(const RolloutChunk& chunk, std::string* out);

}  // namespace qs
