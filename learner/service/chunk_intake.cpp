#include "learner/service/chunk_intake.h"

#include <spdlog/spdlog.h>

#include <algorithm>

namespace qs {

ChunkIntake::ChunkIntake(const ChunkShape& shape, int64_t rows, int max_policy_lag, bool lag_filter)
    : shape_(shape), rows_(rows), max_policy_lag_(max_policy_lag), lag_filter_(lag_filter) {
  batch_.Allocate(rows, shape.steps, shape.steps, shape.image_size, shape.action_vector_size, shape.hidden,
                  shape.channels);
}

bool ChunkIntake::Refuse(ChunkProblem problem, const std::string& source) {
  switch (problem) {
    case ChunkProblem::kNone: return false;
    case ChunkProblem::kWrongRun: dropped_.set_wrong_run(dropped_.wrong_run() + 1); break;
    case ChunkProblem::kBadShape: dropped_.set_bad_shape(dropped_.bad_shape() + 1); break;
    case ChunkProblem::kNonFinite: dropped_.set_non_finite(dropped_.non_finite() + 1); break;
    case ChunkProblem::kBadValue: dropped_.set_bad_value(dropped_.bad_value() + 1); break;
    case ChunkProblem::kCorruptPayload: dropped_.set_corrupt_payload(dropped_.corrupt_payload() + 1); break;
    case ChunkProblem::kPayloadSize: dropped_.set_payload_size(dropped_.payload_size() + 1); break;
    case ChunkProblem::kPayloadClaim: dropped_.set_payload_claim(dropped_.payload_claim() + 1); break;
  }
  spdlog::debug("dropped chunk from {}: {} ({})", source, ChunkProblemName(problem), detail_);
  return true;
}

bool ChunkIntake::Offer(const RolloutChunk& c, uint64_t version, const std::string& source) {
  if (Refuse(CheckChunk(c, shape_, &detail_), source)) return false;
  if (full()) return false;  // the caller takes no more than needed(); kept safe all the same
  const bool stale = lag_filter_ && (c.policy_version() > version ||
                                     version - c.policy_version() > static_cast<uint64_t>(max_policy_lag_));
  // Decoded straight into the next row; a payload that fails is refused as the checks' problems
  // are (the row is not taken, the chunk index not counted).
  if (!stale) {
    detail_ = "decoding the observations";
    if (Refuse(CopyChunkToBatchRow(c, filled_, &batch_), source)) return false;
  }
  uint64_t& expected = next_chunk_[{c.actor_id(), c.env_id()}];
  if (c.chunk_index() > expected) dropped_.set_lost(dropped_.lost() + (c.chunk_index() - expected));
  expected = c.chunk_index() + 1;
  if (stale) {
    dropped_.set_stale(dropped_.stale() + 1);
    return false;
  }
  // Replayed chunks may come from versions this learner never had (another run's future).
  const uint32_t lag = c.policy_version() > version ? 0 : static_cast<uint32_t>(version - c.policy_version());
  lag_sum_ += lag;
  lag_max_ = std::max(lag_max_, lag);
  ++filled_;
  ActorChunks& a = sources_[c.actor_id()];
  ++a.chunks;
  a.min_version = std::min<uint64_t>(a.min_version, c.policy_version());
  a.max_version = std::max<uint64_t>(a.max_version, c.policy_version());
  return true;
}

std::string ChunkIntake::DescribeSources() const {
  std::string out;
  for (const auto& [id, a] : sources_) {
    out += (out.empty() ? "" : "; ") + std::string("actor ") + std::to_string(id) + ": " + std::to_string(a.chunks) +
           " chunks v" + std::to_string(a.min_version) + "..v" + std::to_string(a.max_version);
  }
  return out;
}

void ChunkIntake::StartNextBatch() {
  filled_ = 0;
  lag_sum_ = 0;
  lag_max_ = 0;
  sources_.clear();
}

}  // namespace qs
