// Recurrent minibatches: fixed-length sequences of one env's consecutive steps, each replayed
// from the LSTM state the actor stored at its start, shuffled across sequences (never within).
//
// A minibatch of B = minibatch_size / seq_len sequences is gathered into the time-major layout
// PolicyNet::Evaluate takes: row t * B + b is step t of the minibatch's b-th sequence.
#pragma once

#include <cstdint>
#include <vector>

#include "common/nn/tensor.h"
#include "common/random.h"
#include "learner/ppo/gae.h"
#include "common/rollout/rollout_batch.h"

namespace qs {

struct Minibatch {
  int64_t steps = 0;  // L
  int64_t batch = 0;  // B sequences
  std::vector<uint8_t> obs;            // [L, B, 3, S, S]
  std::vector<float> action_vec;       // [L, B, V]
  std::vector<uint8_t> episode_start;  // [L, B]
  std::vector<int32_t> actions;        // [L, B]
  std::vector<float> old_logp;         // [L, B]
  std::vector<float> old_values;       // [L, B]
  std::vector<float> advantages;       // [L, B] as computed by GAE (normalised by the loss)
  std::vector<float> returns;          // [L, B]
  nn::AlignedVector<float> h0, c0;     // [B, H]; aligned: see common/nn/tensor.h
  int64_t samples() const { return steps * batch; }
};

// A random permutation of the batch's sequence indices (0 .. num_sequences - 1; sequence
// e * sequences_per_env + k starts at env e's step k * seq_len), cut into groups of at most
// sequences_per_minibatch.
std::vector<std::vector<int64_t>> ShuffleSequences(int64_t num_sequences, int64_t sequences_per_minibatch, Rng& rng);

// Copies the listed sequences of batch (with their advantages and returns) into mb, reusing its
// buffers.
void GatherMinibatch(const RolloutBatch& batch, const Advantages& adv, const std::vector<int64_t>& sequences,
                     Minibatch* mb);

}  // namespace qs
