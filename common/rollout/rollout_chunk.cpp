#include "common/rollout/rollout_chunk.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/nn/network_config.h"
#include "proto/config.pb.h"

namespace qs {
namespace {

template <typename Repeated>
bool AllFinite(const Repeated& values) {
  for (float v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace

const char* ChunkProblemName(ChunkProblem p) {
  switch (p) {
    case ChunkProblem::kNone: return "ok";
    case ChunkProblem::kWrongRun: return "wrong_run";
    case ChunkProblem::kBadShape: return "bad_shape";
    case ChunkProblem::kNonFinite: return "non_finite";
    case ChunkProblem::kBadValue: return "bad_value";
    case ChunkProblem::kCorruptPayload: return "corrupt_payload";
    case ChunkProblem::kPayloadSize: return "payload_size";
    case ChunkProblem::kPayloadClaim: return "payload_claim";
  }
  return "unknown";
}

ChunkShape ChunkShapeOf(const RunConfig& cfg) {
  const nn::PolicyNetConfig net = nn::FromProto(cfg.network());
  return {cfg.run_id(),         cfg.ppo().seq_len(), net.image_size, net.action_vector_size, net.state_size(),
          net.n_actions,        net.inputs.channels()};
}

namespace {

ChunkProblem FromPayload(PayloadProblem p) {
  switch (p) {
    case PayloadProblem::kNone: return ChunkProblem::kNone;
    case PayloadProblem::kCorrupt: return ChunkProblem::kCorruptPayload;
    case PayloadProblem::kSize: return ChunkProblem::kPayloadSize;
    case PayloadProblem::kClaim: return ChunkProblem::kPayloadClaim;
  }
  return ChunkProblem::kCorruptPayload;
}

size_t ObservationBytes(const RolloutChunk& c) {
  return static_cast<size_t>(c.num_steps()) * static_cast<size_t>(c.obs_channels()) *
         static_cast<size_t>(c.obs_size()) * static_cast<size_t>(c.obs_size());
}

}  // namespace

void ChunkFromBatchRow(const RolloutBatch& b, int64_t e, const ObsEncoding& encoding, RolloutChunk* c) {
  if (b.steps != b.seq_len) throw std::invalid_argument("ChunkFromBatchRow: batch steps must equal seq_len");
  const int64_t L = b.steps, V = b.action_vector_size, H = b.hidden;
  c->Clear();
  c->set_num_steps(static_cast<int32_t>(L));
  c->set_obs_channels(static_cast<int32_t>(b.channels));
  c->set_obs_size(static_cast<int32_t>(b.image_size));
  c->set_action_vector_size(static_cast<int32_t>(V));
  c->set_lstm_hidden(static_cast<int32_t>(H));
  c->set_obs_codec(encoding.codec);
  EncodeObservations(b.obs_at(e, 0), static_cast<size_t>(L * b.obs_size()), encoding, c->mutable_observations());
  const int64_t r0 = b.row(e, 0);
  c->mutable_action_vectors()->Add(b.action_vec.begin() + r0 * V, b.action_vec.begin() + (r0 + L) * V);
  for (int64_t t = 0; t < L; ++t) {
    const int64_t r = r0 + t;
    c->add_episode_starts(b.episode_start[r] != 0);
    c->add_actions(b.actions[r]);
    c->add_log_probs(b.logp[r]);
    c->add_values(b.values[r]);
    c->add_rewards(b.rewards[r]);
    c->add_terminated(b.terminated[r] != 0);
    c->add_truncated(b.truncated[r] != 0);
    c->add_truncation_values(b.truncation_value[r]);
  }
  c->set_bootstrap_value(b.bootstrap_value[e]);
  // steps == seq_len: the row is one sequence, its stored state is the chunk's initial state.
  c->mutable_initial_h()->Add(b.seq_h.begin() + e * H, b.seq_h.begin() + (e + 1) * H);
  c->mutable_initial_c()->Add(b.seq_c.begin() + e * H, b.seq_c.begin() + (e + 1) * H);
}

ChunkProblem CheckChunk(const RolloutChunk& c, const ChunkShape& s, std::string* detail) {
  auto bad = [&](ChunkProblem p, const std::string& why) {
    if (detail) *detail = why;
    return p;
  };
  if (c.run_id() != s.run_id) return bad(ChunkProblem::kWrongRun, "run_id '" + c.run_id() + "'");
  const int64_t L = c.num_steps();
  if (L != s.steps || c.obs_channels() != s.channels || c.obs_size() != s.image_size ||
      c.action_vector_size() != s.action_vector_size || c.lstm_hidden() != s.hidden) {
    return bad(ChunkProblem::kBadShape, "header shape (steps " + std::to_string(L) + ", obs_channels " +
                                            std::to_string(c.obs_channels()) + ", obs_size " + std::to_string(c.obs_size()) +
                                            ", hidden " + std::to_string(c.lstm_hidden()) + ")");
  }
  const size_t obs_bytes = static_cast<size_t>(L) * static_cast<size_t>(s.channels * s.image_size * s.image_size);
  if (c.obs_codec() == OBS_RAW && c.observations().size() != obs_bytes)
    return bad(ChunkProblem::kBadShape, "observations size");
  const ChunkProblem claim = FromPayload(CheckPayloadClaim(c.obs_codec(), c.observations(), obs_bytes));
  if (claim != ChunkProblem::kNone)
    return bad(claim, "compressed observations: " + std::string(ChunkProblemName(claim)) + " (the shape holds " +
                          std::to_string(obs_bytes) + " bytes)");
  if (c.action_vectors_size() != L * s.action_vector_size) return bad(ChunkProblem::kBadShape, "action_vectors size");
  for (int n : {c.episode_starts_size(), c.actions_size(), c.log_probs_size(), c.values_size(), c.rewards_size(),
                c.terminated_size(), c.truncated_size(), c.truncation_values_size()}) {
    if (n != L) return bad(ChunkProblem::kBadShape, "per-step field size");
  }
  if (c.initial_h_size() != s.hidden || c.initial_c_size() != s.hidden) return bad(ChunkProblem::kBadShape, "initial state size");
  if (!AllFinite(c.action_vectors()) || !AllFinite(c.log_probs()) || !AllFinite(c.values()) || !AllFinite(c.rewards()) ||
      !AllFinite(c.truncation_values()) || !AllFinite(c.initial_h()) || !AllFinite(c.initial_c()) ||
      !std::isfinite(c.bootstrap_value())) {
    return bad(ChunkProblem::kNonFinite, "a float field holds NaN or infinity");
  }
  for (int t = 0; t < L; ++t) {
    if (c.actions(t) < 0 || c.actions(t) >= s.n_actions) return bad(ChunkProblem::kBadValue, "action out of range");
    if (c.log_probs(t) > 1e-4f) return bad(ChunkProblem::kBadValue, "log-probability above 0");
    if (c.terminated(t) && c.truncated(t)) return bad(ChunkProblem::kBadValue, "terminated and truncated at once");
  }
  return ChunkProblem::kNone;
}

ChunkProblem CopyChunkToBatchRow(const RolloutChunk& c, int64_t row, RolloutBatch* b) {
  const int64_t L = b->steps, V = b->action_vector_size, H = b->hidden;
  const int64_t r0 = b->row(row, 0);
  const ChunkProblem decoded = FromPayload(
      DecodeObservations(c.obs_codec(), c.observations(), b->obs_at(row, 0), static_cast<size_t>(L * b->obs_size())));
  if (decoded != ChunkProblem::kNone) return decoded;
  std::copy(c.action_vectors().begin(), c.action_vectors().end(), b->action_vec.begin() + r0 * V);
  for (int64_t t = 0; t < L; ++t) {
    const int64_t r = r0 + t;
    b->episode_start[r] = c.episode_starts(t);
    b->actions[r] = c.actions(t);
    b->logp[r] = c.log_probs(t);
    b->values[r] = c.values(t);
    b->rewards[r] = c.rewards(t);
    b->terminated[r] = c.terminated(t);
    b->truncated[r] = c.truncated(t);
    b->truncation_value[r] = c.truncation_values(t);
  }
  b->bootstrap_value[row] = c.bootstrap_value();
  std::copy(c.initial_h().begin(), c.initial_h().end(), b->seq_h.begin() + row * H);
  std::copy(c.initial_c().begin(), c.initial_c().end(), b->seq_c.begin() + row * H);
  return ChunkProblem::kNone;
}

ChunkProblem DecodeChunkObservations(const RolloutChunk& c, std::string* out) {
  const size_t bytes = ObservationBytes(c);
  const ChunkProblem claim = FromPayload(CheckPayloadClaim(c.obs_codec(), c.observations(), bytes));
  if (claim != ChunkProblem::kNone) return claim;
  out->resize(bytes);
  return FromPayload(DecodeObservations(c.obs_codec(), c.observations(), reinterpret_cast<uint8_t*>(out->data()), bytes));
}

}  // namespace qs
