// RolloutBatch: one PPO update's experience, E envs x T steps, what the actors fill.
//
// Env-major: row r = e * T + t is env e's step t, so a BPTT sequence is a contiguous run of rows.
// For every step the actor records the observation it acted on, the action, the behaviour
// policy's log-probability and value, then the reward and how the step ended:
//   terminated: the episode reached a terminal state (success): no value after it.
//   truncated:  the episode hit the time limit: the return is bootstrapped from
//               truncation_value = V(final observation), computed with the LSTM state after the
//               step (the env resets right after, so the actor must take it before resetting).
// episode_start[e, t] marks the first observation of an episode; the LSTM state entering that
// step is zeroed (by the actor in Act, by the learner in Evaluate). At t = 0 it must be set if the
// previous batch's last step ended an episode (or the env was just created).
// bootstrap_value[e] = V(observation after step T-1) with the state after it, used unless that
// step ended an episode.
// seq_h / seq_c hold the LSTM state entering step k * seq_len of every env, as Act received it
// (before the episode-start mask): the learner replays each sequence from there.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace qs {

struct RolloutBatch {
  int64_t envs = 0;                // E
  int64_t steps = 0;               // T (a multiple of seq_len)
  int64_t seq_len = 0;             // L
  int64_t image_size = 0;          // S
  int64_t action_vector_size = 0;  // V
  int64_t hidden = 0;              // H, the LSTM width
  int64_t channels = 3;            // C: the images the network reads (ObservationInputs::channels)

  std::vector<uint8_t> obs;               // [E, T, C, S, S] of depth, local map, global map
  std::vector<float> action_vec;          // [E, T, V]
  std::vector<uint8_t> episode_start;     // [E, T]
  std::vector<int32_t> actions;           // [E, T]
  std::vector<float> logp;                // [E, T] behaviour log π(a | history)
  std::vector<float> values;              // [E, T] behaviour V(history)
  std::vector<float> rewards;             // [E, T]
  std::vector<uint8_t> terminated;        // [E, T]
  std::vector<uint8_t> truncated;         // [E, T]
  std::vector<float> truncation_value;    // [E, T] read only where truncated
  std::vector<float> bootstrap_value;     // [E]
  std::vector<float> seq_h, seq_c;        // [E, T / L, H]

  // Sizes every buffer for the given shape and zeroes it (channels: all three images unless the
  // network's observation switches turn some off).
  void Allocate(int64_t envs, int64_t steps, int64_t seq_len, int64_t image_size, int64_t action_vector_size,
                int64_t hidden, int64_t channels = 3);

  int64_t samples() const { return envs * steps; }
  int64_t sequences_per_env() const { return seq_len ? steps / seq_len : 0; }
  int64_t num_sequences() const { return envs * sequences_per_env(); }
  int64_t row(int64_t e, int64_t t) const { return e * steps + t; }
  int64_t obs_size() const { return channels * image_size * image_size; }  // bytes of one observation
  uint8_t* obs_at(int64_t e, int64_t t) { return obs.data() + row(e, t) * obs_size(); }
  const uint8_t* obs_at(int64_t e, int64_t t) const { return obs.data() + row(e, t) * obs_size(); }

  float* action_vec_at(int64_t e, int64_t t) { return action_vec.data() + row(e, t) * action_vector_size; }
  // If t starts a sequence (t % seq_len == 0), stores the state entering it; otherwise nothing.
  void RecordState(int64_t e, int64_t t, const float* h, const float* c);
};

// What can be wrong with a batch, as CheckChunk's ChunkProblem is for a chunk.
enum class BatchProblem { kNone, kBadShape, kBadValue, kNonFinite };
const char* BatchProblemName(BatchProblem p);

// kNone if the batch is well formed: consistent sizes, steps a multiple of seq_len, actions in
// [0, n_actions), every float finite. Otherwise the first problem, and its one-line description
// in *detail.
[[nodiscard]] BatchProblem CheckRolloutBatch(const RolloutBatch& batch, int64_t n_actions, std::string* detail);

}  // namespace qs
