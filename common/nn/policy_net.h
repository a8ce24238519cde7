// PolicyNet: the thesis's CNN + LSTM actor-critic (§3.2.4, Table 3.1, Fig. 3.5).
//
//   depth  [S,S] u8 /255 ─ conv 8x8/4 ─ReLU─ conv 4x4/2 ─ReLU─ conv 3x3/1 ─ReLU─ FC ─ReLU─ [F] ┐
//   local  [S,S] u8 /255 ─ (same architecture, own weights) ─────────────────────────── [F] ┤
//   global [S,S] u8 /255 ─ (same architecture, own weights) ─────────────────────────── [F] ┼ concat
//   action vector [V] ─ FC ─ReLU─────────────────────────────────────────────────────── [E] ┘ [3F+E]
//   ─ LSTM [H] ─┬─ actor:  FC [64] ─ReLU─ FC [A]  -> logits (categorical policy)
//               └─ critic: FC [64] ─ReLU─ FC [1]  -> value
// Two options (NetworkConfig): head_hidden_first P puts a FC [P] ─ReLU─ before each head's FC [64],
// and critic_lstm gives the critic an LSTM [H] of its own on the same concat, in which case the
// recurrent state of an env (every h and c below) is [h_actor, h_critic]: state_size() = 2H.
// critic_detached keeps one LSTM but stops the value gradient at its output (the critic head
// alone learns from the value loss).
// The observation switches (config().inputs, the ablations of thesis §5.3) remove an input's
// branch: no encoder or embedding, a concat without its columns (docs/network.md, "Ablations").
// With the thesis widths (S 84, convs 32/64/64, F 256, E 64, H 256, A 6) the concat is 832 wide
// and there are 3,774,887 parameters, all in one contiguous buffer described by layout()
// (names and shapes in docs/network.md); grads() has the same layout.
//
// Two entry points:
//  * Act: one step for K envs (the actors). Takes each env's LSTM state and episode-start flag,
//    returns the sampled (or greedy) action, its log-probability, the value and the new state.
//  * Evaluate + Backward: a time-major minibatch of B sequences of T steps each (the learner).
//    Evaluate keeps every activation the backward needs; Backward takes the gradients of the loss
//    with respect to the logits and the values and accumulates (+=) the parameter gradients.
// Both compute the same function: the state entering a step whose episode_start flag is set is
// zeroed, so replaying a rollout's sequences from their stored initial state reproduces the
// actor's logits exactly (up to float summation order).
//
// Precision (config().precision, common/nn/precision.h): in bf16 the matrix products of Act,
// Evaluate and Backward take bf16 operands, the parameters' from a bf16 copy that is rounded again
// only after params() was written through, in the parts config().bf16_parts names (all by
// default); everything else is fp32. A double network is fp64. Each call passes the modes to its
// layers explicitly (common/nn/gemm_mode.h).
//
// T is float for use; double exists for the finite-difference gradient checks.
// Not thread-safe: one PolicyNetT per thread. Act and Evaluate/Backward use separate workspaces,
// so an Act call between Evaluate and Backward does not disturb the backward.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "common/nn/bf16_gemm.h"
#include "common/nn/gemm_mode.h"
#include "common/nn/network_config.h"
#include "common/nn/param_layout.h"
#include "common/random.h"

namespace qs::nn {

// N observations. Image k (0 depth, 1 local map, 2 global map) of sample i is the S*S bytes at
// images[k] + i * image_stride, row-major; only the images the network reads (config().inputs)
// are looked at, the others may be null. action_vec [N, V] (read only if inputs.action_vector).
struct ObsView {
  const uint8_t* images[PolicyNetConfig::kImages] = {nullptr, nullptr, nullptr};
  int64_t image_stride = 0;
  const float* action_vec = nullptr;
};

// The view of packed observations obs [N, C, S, S] holding the C = inputs.channels() images that
// are read, in image order (how RolloutBatch and chunks store them).
ObsView PackedObs(const uint8_t* obs, const float* action_vec, int64_t image_size,
                  const ObservationInputs& inputs = ObservationInputs{});

enum class ActMode { kSample, kGreedy };

template <typename T>
class PolicyNetT {
 public:
  // Builds the layout and initialises the parameters from cfg.init_seed.
  explicit PolicyNetT(const PolicyNetConfig& cfg);
  ~PolicyNetT();
  PolicyNetT(const PolicyNetT&) = delete;
  PolicyNetT& operator=(const PolicyNetT&) = delete;

  const PolicyNetConfig& config() const { return cfg_; }
  const ParamLayout& layout() const { return layout_; }
  int64_t num_params() const { return layout_.size(); }
  // [num_params]. Writing goes through the non-const params(), taken each time anew (it marks
  // the bf16 copy stale); a pointer kept across Act/Evaluate calls must not be written through.
  T* params() {
    params_changed_ = true;
    return params_.data();
  }
  const T* params() const { return params_.data(); }
  T* grads() { return grads_.data(); }                // [num_params]
  const T* grads() const { return grads_.data(); }
  void ZeroGrad();

  // Initialisation by network.init (docs/network.md): orthogonal (gain √2 for convolutions and
  // hidden FC layers, 1 for the LSTM weights and the value output, 0.01 for the policy output;
  // zero biases), or PyTorch's defaults (uniform, bounded by 1/√fan_in; 1/√H in the LSTMs).
  // Each tensor draws from its own stream DeriveSeed(seed, tensor index).
  void Initialize(uint64_t seed);

  struct ActInput {
    ObsView obs;                             // K observations
    const uint8_t* episode_start = nullptr;  // [K]: nonzero zeroes that env's state first
    const T* h = nullptr;                    // [K, S] state entering this step, S = state_size()
    const T* c = nullptr;                    // [K, S]
    int64_t k = 0;
  };
  struct ActOutput {
    T* h = nullptr;             // [K, S] state after this step (may alias ActInput::h)
    T* c = nullptr;             // [K, S] (may alias ActInput::c)
    int32_t* action = nullptr;  // [K]
    float* logp = nullptr;      // [K] log-probability of the chosen action
    float* value = nullptr;     // [K]
    float* logits = nullptr;    // [K, A], optional
  };
  // rng is used only by ActMode::kSample, once per env in env order.
  void Act(const ActInput& in, const ActOutput& out, ActMode mode, Rng* rng);

  struct SequenceInput {
    ObsView obs;                             // N = steps * batch samples, time-major: row t * batch + b
    const uint8_t* episode_start = nullptr;  // [N]
    const T* h0 = nullptr;                   // [batch, S] state entering step 0 of each sequence
    const T* c0 = nullptr;                   // [batch, S]
    int64_t steps = 0;                       // T
    int64_t batch = 0;                       // B
  };
  // Forward over the minibatch. The memory `in` points to must stay valid until Backward.
  void Evaluate(const SequenceInput& in);
  const T* logits() const;   // [N, A] from the last Evaluate
  const T* values() const;   // [N]
  const T* final_h() const;  // [B, S] state after the last step
  const T* final_c() const;  // [B, S]

  // dlogits [N, A], dvalues [N] (either may be null): gradients of the loss with respect to the
  // last Evaluate's outputs. Accumulates into grads().
  void Backward(const T* dlogits, const T* dvalues);

  // Bytes held by the workspaces (activations and their gradients), for the memory benchmark.
  int64_t workspace_bytes() const;

  // The precision the products run in: config().precision where this CPU runs it (fp32 for a
  // double network and where RunnablePrecision falls back).
  Precision precision() const { return precision_; }

 private:
  struct Offsets;
  struct HeadOffsets;
  struct Workspace;
  // The modes of one call's products, part by part.
  struct PartGemm {
    LayerGemm encoders, lstm, critic_lstm, actor_head, critic_head;
  };
  void Forward(const ObsView& obs, const uint8_t* starts, const T* h0, const T* c0, int64_t steps, int64_t batch,
               const PartGemm& gemm, Workspace& ws);
  // One head: [first layer] -> hidden -> out over x [n, H]; the backward accumulates into dx.
  void HeadForward(const HeadOffsets& o, int64_t out, int64_t n, const T* x, T* first, T* hidden, T* y,
                   const LayerGemm& gemm) const;
  void HeadBackward(const HeadOffsets& o, int64_t out, int64_t n, const T* x, const T* first,
                    const T* hidden, const T* dy, const LayerGemm& gemm, Workspace& ws, T* dx);
  // bf16 with the parameters' copy (rounded again if params() was written) in the parts
  // config().bf16_parts names, where the precision is bf16; fp32 everywhere else.
  PartGemm PrepareGemm();

  PolicyNetConfig cfg_;
  ParamLayout layout_;
  std::unique_ptr<Offsets> off_;
  AlignedVector<T> params_, grads_;  // aligned: see AlignedVector in common/nn/tensor.h
  Precision precision_ = Precision::kFp32;
  AlignedVector<uint16_t> params_bf16_;  // bf16 precision: params_ rounded
  Bf16Params bf16_params_;
  bool params_changed_ = true;  // since params_bf16_ was rounded
  std::unique_ptr<Workspace> act_ws_, train_ws_;
  SequenceInput last_;  // the input of the last Evaluate
};

using PolicyNet = PolicyNetT<float>;

}  // namespace qs::nn
