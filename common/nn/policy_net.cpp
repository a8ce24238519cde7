#include "common/nn/policy_net.h"

#include <omp.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>
#include <type_traits>

#include "common/nn/categorical.h"
#include "common/nn/concat.h"
#include "common/nn/conv2d.h"
#include "common/nn/init.h"
#include "common/nn/linear.h"
#include "common/nn/lstm.h"
#include "common/nn/mlp_head.h"
#include "common/nn/relu.h"

namespace qs::nn {

ObsView PackedObs(const uint8_t* obs, const float* action_vec, int64_t image_size, const ObservationInputs& inputs) {
  ObsView v;
  const int64_t plane = image_size * image_size;
  int j = 0;
  for (int k = 0; k < PolicyNetConfig::kImages; ++k)
    if (inputs.image[k]) v.images[k] = obs + (j++) * plane;
  v.image_stride = inputs.channels() * plane;
  v.action_vec = action_vec;
  return v;
}

namespace {

// Below this many samples the three encoders run concurrently instead of splitting each layer.
constexpr int64_t kSmallBatch = 4;

struct EncoderShapes {
  Conv2dShape c1, c2, c3;
  LinearShape fc;
};

EncoderShapes MakeEncoderShapes(const PolicyNetConfig& cfg) {
  EncoderShapes e;
  const int64_t s = cfg.image_size;
  e.c1 = {s, s, 1, cfg.conv1_channels, 8, 4};
  e.c2 = {e.c1.out_h(), e.c1.out_w(), cfg.conv1_channels, cfg.conv2_channels, 4, 2};
  e.c3 = {e.c2.out_h(), e.c2.out_w(), cfg.conv2_channels, cfg.conv3_channels, 3, 1};
  e.fc = {e.c3.out_size(), cfg.encoder_features};
  return e;
}

}  // namespace

template <typename T>
struct PolicyNetT<T>::HeadOffsets {
  int64_t w0, b0;  // the first hidden layer, only with cfg.head_hidden_first > 0
  int64_t w1, b1, w2, b2;
};

// Offsets of every tensor in the parameter buffer (and in grads, Adam moments).
template <typename T>
struct PolicyNetT<T>::Offsets {
  struct Encoder {
    int64_t c1w, c1b, c2w, c2b, c3w, c3b, fcw, fcb;
  } enc[PolicyNetConfig::kImages];
  int64_t emb_w, emb_b;
  struct Lstm {
    int64_t wih, whh, bih, bhh;
  } lstm, critic_lstm;  // critic_lstm only with cfg.critic_lstm
  HeadOffsets actor, critic;
};

// Activations of the last forward (N = rows it was sized for) and, for the training workspace,
// the gradient buffers of the backward. Every buffer is [N, ...] row-major.
template <typename T>
struct PolicyNetT<T>::Workspace {
  AlignedVector<T> a1[PolicyNetConfig::kImages];    // [N, OH1, OW1, C1] post-ReLU
  AlignedVector<T> a2[PolicyNetConfig::kImages];    // [N, OH2, OW2, C2]
  // bf16 precision keeps a1 and a2 in bf16 instead (bf16_acts): their only readers are conv2's and
  // conv3's products, which round them to bf16 anyway, and the ReLU masks, which rounding keeps
  // (a positive fp32 subnormal excepted: bf16 flushes it). Same results, half their memory: they
  // are three quarters of the minibatch's activations.
  AlignedVector<Bf16> a1_bf16[PolicyNetConfig::kImages], a2_bf16[PolicyNetConfig::kImages];
  bool bf16_acts = false;                           // which of the two the last forward filled
  AlignedVector<T> a3[PolicyNetConfig::kImages];    // [N, OH3, OW3, C3] = FC input (y, x, c order)
  AlignedVector<T> feat[PolicyNetConfig::kImages];  // [N, F] post-ReLU
  AlignedVector<T> av;                              // [N, V] action vector as T
  AlignedVector<T> emb;                             // [N, E] post-ReLU
  AlignedVector<T> x;                               // [N, 3F + E] LSTM input
  AlignedVector<T> gates, hp, cp, c, h;             // [N, 4H], [N, H] x 4 (LstmCache)
  // The critic's LSTM (cfg.critic_lstm): its cache, and the halves of the state entering step 0.
  AlignedVector<T> cgates, chp, ccp, cc, ch;        // [N, 4H], [N, H] x 4
  AlignedVector<T> h0a, c0a, h0c, c0c;              // [B, H] x 4
  AlignedVector<T> final_h, final_c;                // [B, 2H] the state after the last step
  AlignedVector<T> actor_first, critic_first;       // [N, P] post-ReLU (cfg.head_hidden_first)
  AlignedVector<T> actor_hidden, logits;            // [N, 64], [N, A]
  AlignedVector<T> critic_hidden, values;           // [N, 64], [N]
  // Backward only. Encoders are differentiated one after the other and share d_a*.
  AlignedVector<T> d_a1, d_a2, d_a3;                // [N, OH, OW, C] of one encoder
  AlignedVector<T> d_feat[PolicyNetConfig::kImages];// [N, F]
  AlignedVector<T> d_emb, dx, dh, dgates;           // [N, E], [N, 3F+E], [N, H], [N, 4H]
  AlignedVector<T> d_hidden, d_first, dh_critic;   // [N, 64], [N, P] head scratch; [N, H]
  // The state entering step 0 (the forward reads it there; the backward needs nothing of it).
  int64_t steps = 0, batch = 0;

  LstmCache<T> lstm() { return {gates.data(), hp.data(), cp.data(), c.data(), h.data()}; }
  LstmCache<T> critic_lstm() { return {cgates.data(), chp.data(), ccp.data(), cc.data(), ch.data()}; }

  int64_t bytes() const {
    size_t n = 0, n_bf16 = 0;
    for (int k = 0; k < PolicyNetConfig::kImages; ++k) {
      n += a1[k].capacity() + a2[k].capacity() + a3[k].capacity() + feat[k].capacity() + d_feat[k].capacity();
      n_bf16 += a1_bf16[k].capacity() + a2_bf16[k].capacity();
    }
    for (const auto* v : {&av, &emb, &x, &gates, &hp, &cp, &c, &h, &cgates, &chp, &ccp, &cc, &ch, &h0a, &c0a, &h0c,
                          &c0c, &final_h, &final_c, &actor_first, &critic_first, &actor_hidden, &logits,
                          &critic_hidden, &values, &d_a1, &d_a2, &d_a3, &d_emb, &dx, &dh, &dgates, &d_hidden,
                          &d_first, &dh_critic})
      n += v->capacity();
    return static_cast<int64_t>(n * sizeof(T) + n_bf16 * sizeof(Bf16));
  }
};

template <typename T>
PolicyNetT<T>::PolicyNetT(const PolicyNetConfig& cfg)
    : cfg_(cfg), off_(std::make_unique<Offsets>()), act_ws_(std::make_unique<Workspace>()),
      train_ws_(std::make_unique<Workspace>()) {
  assert(cfg.image_size >= 36);
  const EncoderShapes e = MakeEncoderShapes(cfg);
  // Only the inputs that are read get a branch; the remaining tensors keep their names.
  for (int k = 0; k < PolicyNetConfig::kImages; ++k) {
    if (!cfg.inputs.image[k]) continue;
    const std::string p = kImageNames[k];
    auto& o = off_->enc[k];
    o.c1w = layout_.Add(p + ".conv1.weight", {e.c1.out_c, e.c1.kernel, e.c1.kernel, e.c1.in_c});
    o.c1b = layout_.Add(p + ".conv1.bias", {e.c1.out_c});
    o.c2w = layout_.Add(p + ".conv2.weight", {e.c2.out_c, e.c2.kernel, e.c2.kernel, e.c2.in_c});
    o.c2b = layout_.Add(p + ".conv2.bias", {e.c2.out_c});
    o.c3w = layout_.Add(p + ".conv3.weight", {e.c3.out_c, e.c3.kernel, e.c3.kernel, e.c3.in_c});
    o.c3b = layout_.Add(p + ".conv3.bias", {e.c3.out_c});
    o.fcw = layout_.Add(p + ".fc.weight", {e.fc.out, e.fc.in});
    o.fcb = layout_.Add(p + ".fc.bias", {e.fc.out});
  }
  const int64_t H = cfg.lstm_hidden, Hh = cfg.head_hidden, P = cfg.head_hidden_first;
  if (cfg.inputs.action_vector) {
    off_->emb_w = layout_.Add("action.fc.weight", {cfg.action_features, cfg.action_vector_size});
    off_->emb_b = layout_.Add("action.fc.bias", {cfg.action_features});
  }
  auto add_lstm = [&](const std::string& p, typename Offsets::Lstm& o) {
    o.wih = layout_.Add(p + ".weight_ih", {4 * H, cfg.concat_features()});
    o.whh = layout_.Add(p + ".weight_hh", {4 * H, H});
    o.bih = layout_.Add(p + ".bias_ih", {4 * H});
    o.bhh = layout_.Add(p + ".bias_hh", {4 * H});
  };
  add_lstm("lstm", off_->lstm);
  if (cfg.critic_lstm) add_lstm("critic_lstm", off_->critic_lstm);
  // Without a first layer the tensors and their order are those of the original network, so its
  // layout hash and initial values are unchanged.
  auto add_head = [&](const std::string& p, int64_t out, HeadOffsets& o) {
    if (P > 0) {
      o.w0 = layout_.Add(p + ".fc0.weight", {P, H});
      o.b0 = layout_.Add(p + ".fc0.bias", {P});
    }
    o.w1 = layout_.Add(p + ".fc1.weight", {Hh, P > 0 ? P : H});
    o.b1 = layout_.Add(p + ".fc1.bias", {Hh});
    o.w2 = layout_.Add(p + ".out.weight", {out, Hh});
    o.b2 = layout_.Add(p + ".out.bias", {out});
  };
  add_head("actor", cfg.n_actions, off_->actor);
  add_head("critic", 1, off_->critic);
  params_.assign(static_cast<size_t>(layout_.size()), T(0));
  grads_.assign(static_cast<size_t>(layout_.size()), T(0));
  Initialize(cfg.init_seed);
  if constexpr (std::is_same_v<T, float>) precision_ = RunnablePrecision(cfg.precision);
}

template <typename T>
PolicyNetT<T>::~PolicyNetT() = default;

template <typename T>
void PolicyNetT<T>::ZeroGrad() {
  std::fill(grads_.begin(), grads_.end(), T(0));
}

template <typename T>
void PolicyNetT<T>::Initialize(uint64_t seed) {
  params_changed_ = true;
  const auto& tensors = layout_.tensors();
  auto is_lstm = [](const std::string& name) { return name.rfind("lstm.", 0) == 0 || name.rfind("critic_lstm.", 0) == 0; };
  for (size_t i = 0; i < tensors.size(); ++i) {
    const ParamTensor& t = tensors[i];
    T* p = params_.data() + t.offset;
    if (cfg_.init == PolicyNetConfig::Init::kPytorch) {
      // torch.nn's reset_parameters(): Linear and Conv2d draw weights from kaiming_uniform(a=√5),
      // which is U(±1/√fan_in), and biases from U(±1/√fan_in) of their weight; LSTM draws every
      // parameter from U(±1/√hidden). A bias's fan-in is that of the weight of the same layer.
      double bound;
      if (is_lstm(t.name)) {
        bound = 1.0 / std::sqrt(static_cast<double>(t.shape[0] / 4));  // [4H, ...]: H
      } else if (t.shape.size() == 1) {
        const std::string weight = t.name.substr(0, t.name.size() - std::string("bias").size()) + "weight";
        const ParamTensor& w = layout_.Find(weight);
        bound = 1.0 / std::sqrt(static_cast<double>(w.size() / w.shape[0]));
      } else {
        bound = 1.0 / std::sqrt(static_cast<double>(t.size() / t.shape[0]));
      }
      Rng rng(DeriveSeed(seed, i));
      for (int64_t k = 0; k < t.size(); ++k) p[k] = static_cast<T>(rng.Uniform(-bound, bound));
      continue;
    }
    if (t.shape.size() == 1) {  // every bias
      std::fill(p, p + t.size(), T(0));
      continue;
    }
    double gain = std::sqrt(2.0);
    if (t.name == "actor.out.weight") gain = 0.01;
    else if (t.name == "critic.out.weight") gain = 1.0;
    else if (is_lstm(t.name)) gain = 1.0;
    Rng rng(DeriveSeed(seed, i));
    OrthogonalInit(p, t.shape[0], t.size() / t.shape[0], gain, rng);
  }
}

template <typename T>
void PolicyNetT<T>::Forward(const ObsView& obs, const uint8_t* starts, const T* h0, const T* c0, int64_t steps,
                            int64_t batch, const PartGemm& gemm, Workspace& ws) {
  const PolicyNetConfig& cfg = cfg_;
  const EncoderShapes e = MakeEncoderShapes(cfg);
  const int64_t N = steps * batch, F = cfg.encoder_features, E = cfg.action_features, V = cfg.action_vector_size;
  const int64_t H = cfg.lstm_hidden, Hh = cfg.head_hidden, A = cfg.n_actions, X = cfg.concat_features();
  const T* P = params_.data();
  ws.steps = steps;
  ws.batch = batch;
  const T scale = T(1) / T(255);
  // Reserve first: the encoders may then run concurrently without touching shared vectors.
  const ObservationInputs& in = cfg.inputs;
  std::vector<int> used;  // the images read, in order
  for (int k = 0; k < PolicyNetConfig::kImages; ++k)
    if (in.image[k]) used.push_back(k);
  const int n_used = static_cast<int>(used.size());
  // conv1's and conv2's outputs are kept in bf16 where every product that reads them rounds them
  // anyway: the next convolution's forward and its weight gradient.
  ws.bf16_acts = false;
  if constexpr (std::is_same_v<T, float>) ws.bf16_acts = gemm.encoders.data.bf16 && gemm.encoders.weight_grad.bf16;
  for (int k : used) {
    if (ws.bf16_acts) {
      Reserve(ws.a1_bf16[k], N * e.c1.out_size());
      Reserve(ws.a2_bf16[k], N * e.c2.out_size());
    } else {
      Reserve(ws.a1[k], N * e.c1.out_size());
      Reserve(ws.a2[k], N * e.c2.out_size());
    }
    Reserve(ws.a3[k], N * e.c3.out_size());
    Reserve(ws.feat[k], N * F);
  }
  // a1 and a2 are T or Bf16 (ws.bf16_acts).
  auto encode_into = [&](int k, auto* a1, auto* a2) {
    const auto& o = off_->enc[k];
    T* a3 = ws.a3[k].data();
    T* feat = ws.feat[k].data();
    const LayerGemm& g = gemm.encoders;
    Conv2dForward<T, uint8_t>(e.c1, N, obs.images[k], obs.image_stride, scale, P + o.c1w, P + o.c1b, a1, g);
    ReluForward(N * e.c1.out_size(), a1);
    Conv2dForward<T>(e.c2, N, a1, e.c1.out_size(), T(1), P + o.c2w, P + o.c2b, a2, g);
    ReluForward(N * e.c2.out_size(), a2);
    Conv2dForward<T>(e.c3, N, a2, e.c2.out_size(), T(1), P + o.c3w, P + o.c3b, a3, g);
    ReluForward<T>(N * e.c3.out_size(), a3);
    LinearForward<T>(e.fc, N, a3, P + o.fcw, P + o.fcb, feat, g);
    ReluForward<T>(N * F, feat);
  };
  auto encode = [&](int k) {
    if constexpr (std::is_same_v<T, float>) {
      if (ws.bf16_acts) return encode_into(k, ws.a1_bf16[k].data(), ws.a2_bf16[k].data());
    }
    encode_into(k, ws.a1[k].data(), ws.a2[k].data());
  };
  // A few samples (Act for one or two envs) are too little work to split inside a layer; run the
  // encoders side by side instead, each on one thread. Larger batches split every layer.
  if (N < kSmallBatch && n_used > 1 && !omp_in_parallel() && omp_get_max_threads() > 1) {
#pragma omp parallel for schedule(dynamic, 1) num_threads(std::min(omp_get_max_threads(), n_used))
    for (int j = 0; j < n_used; ++j) encode(used[j]);
  } else {
    for (int k : used) encode(k);
  }
  std::vector<const T*> parts;
  std::vector<int64_t> widths;
  for (int k : used) {
    parts.push_back(ws.feat[k].data());
    widths.push_back(F);
  }
  if (in.action_vector) {
    T* av = Reserve(ws.av, N * V);
    for (int64_t i = 0; i < N * V; ++i) av[i] = static_cast<T>(obs.action_vec[i]);
    T* emb = Reserve(ws.emb, N * E);
    LinearForward<T>({V, E}, N, av, P + off_->emb_w, P + off_->emb_b, emb, gemm.encoders);
    ReluForward<T>(N * E, emb);
    parts.push_back(emb);
    widths.push_back(E);
  }
  T* x = Reserve(ws.x, N * X);
  ConcatForward<T>(N, parts, widths, x);

  Reserve(ws.gates, N * 4 * H);
  Reserve(ws.hp, N * H);
  Reserve(ws.cp, N * H);
  Reserve(ws.c, N * H);
  Reserve(ws.h, N * H);
  const T *h0a = h0, *c0a = c0, *h0c = nullptr, *c0c = nullptr;
  if (cfg.critic_lstm) {
    // The state is [h_actor, h_critic] per env: split it into the two LSTMs' [B, H] inputs.
    T* ha = Reserve(ws.h0a, batch * H);
    T* ca = Reserve(ws.c0a, batch * H);
    T* hc = Reserve(ws.h0c, batch * H);
    T* cc = Reserve(ws.c0c, batch * H);
    for (int64_t b = 0; b < batch; ++b) {
      std::copy(h0 + b * 2 * H, h0 + b * 2 * H + H, ha + b * H);
      std::copy(h0 + b * 2 * H + H, h0 + (b + 1) * 2 * H, hc + b * H);
      std::copy(c0 + b * 2 * H, c0 + b * 2 * H + H, ca + b * H);
      std::copy(c0 + b * 2 * H + H, c0 + (b + 1) * 2 * H, cc + b * H);
    }
    h0a = ha, c0a = ca, h0c = hc, c0c = cc;
  }
  LstmForward<T>({X, H}, steps, batch, x, starts, h0a, c0a, P + off_->lstm.wih, P + off_->lstm.whh,
                 P + off_->lstm.bih, P + off_->lstm.bhh, ws.lstm(), gemm.lstm);
  const T* critic_in = ws.h.data();
  if (cfg.critic_lstm) {
    Reserve(ws.cgates, N * 4 * H);
    Reserve(ws.chp, N * H);
    Reserve(ws.ccp, N * H);
    Reserve(ws.cc, N * H);
    Reserve(ws.ch, N * H);
    const auto& o = off_->critic_lstm;
    LstmForward<T>({X, H}, steps, batch, x, starts, h0c, c0c, P + o.wih, P + o.whh, P + o.bih, P + o.bhh,
                   ws.critic_lstm(), gemm.critic_lstm);
    critic_in = ws.ch.data();
    // The final state, [h_actor, h_critic] per env, from the last step's rows of both LSTMs.
    T* fh = Reserve(ws.final_h, batch * 2 * H);
    T* fc = Reserve(ws.final_c, batch * 2 * H);
    const int64_t last = (steps - 1) * batch * H;
    for (int64_t b = 0; b < batch; ++b) {
      std::copy(ws.h.data() + last + b * H, ws.h.data() + last + (b + 1) * H, fh + b * 2 * H);
      std::copy(ws.ch.data() + last + b * H, ws.ch.data() + last + (b + 1) * H, fh + b * 2 * H + H);
      std::copy(ws.c.data() + last + b * H, ws.c.data() + last + (b + 1) * H, fc + b * 2 * H);
      std::copy(ws.cc.data() + last + b * H, ws.cc.data() + last + (b + 1) * H, fc + b * 2 * H + H);
    }
  }
  HeadForward(off_->actor, A, N, ws.h.data(), Reserve(ws.actor_first, N * cfg.head_hidden_first),
              Reserve(ws.actor_hidden, N * Hh), Reserve(ws.logits, N * A), gemm.actor_head);
  HeadForward(off_->critic, 1, N, critic_in, Reserve(ws.critic_first, N * cfg.head_hidden_first),
              Reserve(ws.critic_hidden, N * Hh), Reserve(ws.values, N), gemm.critic_head);
}

template <typename T>
void PolicyNetT<T>::HeadForward(const HeadOffsets& o, int64_t out, int64_t n, const T* x, T* first,
                                T* hidden, T* y, const LayerGemm& gemm) const {
  const int64_t H = cfg_.lstm_hidden, Hh = cfg_.head_hidden, Pw = cfg_.head_hidden_first;
  const T* P = params_.data();
  if (Pw > 0) {
    LinearForward<T>({H, Pw}, n, x, P + o.w0, P + o.b0, first, gemm);
    ReluForward<T>(n * Pw, first);
    x = first;
  }
  MlpHeadForward<T>({Pw > 0 ? Pw : H, Hh, out}, n, x, P + o.w1, P + o.b1, P + o.w2, P + o.b2, hidden, y, gemm);
}

template <typename T>
void PolicyNetT<T>::HeadBackward(const HeadOffsets& o, int64_t out, int64_t n, const T* x, const T* first,
                                 const T* hidden, const T* dy, const LayerGemm& gemm, Workspace& ws, T* dx) {
  const int64_t H = cfg_.lstm_hidden, Hh = cfg_.head_hidden, Pw = cfg_.head_hidden_first;
  const T* P = params_.data();
  T* G = grads_.data();
  T* d_hidden = Reserve(ws.d_hidden, n * Hh);
  if (Pw == 0) {
    MlpHeadBackward<T>({H, Hh, out}, n, x, P + o.w1, P + o.w2, hidden, dy, d_hidden, dx, G + o.w1, G + o.b1,
                       G + o.w2, G + o.b2, gemm);
    return;
  }
  T* d_first = Reserve(ws.d_first, n * Pw);
  std::fill(d_first, d_first + n * Pw, T(0));
  MlpHeadBackward<T>({Pw, Hh, out}, n, first, P + o.w1, P + o.w2, hidden, dy, d_hidden, d_first, G + o.w1, G + o.b1,
                     G + o.w2, G + o.b2, gemm);
  ReluBackward<T>(n * Pw, first, d_first);
  LinearBackward<T>({H, Pw}, n, x, P + o.w0, d_first, dx, G + o.w0, G + o.b0, gemm);
}

template <typename T>
typename PolicyNetT<T>::PartGemm PolicyNetT<T>::PrepareGemm() {
  PartGemm g;  // fp32 everywhere
  if (precision_ != Precision::kBf16) return g;
  if constexpr (std::is_same_v<T, float>) {
    if (params_changed_) {
      const int64_t n = layout_.size();
      RoundToBf16(params_.data(), n, Reserve(params_bf16_, n));
      bf16_params_ = {params_.data(), params_bf16_.data(), n};
      params_changed_ = false;
    }
    const Bf16Parts& on = cfg_.bf16_parts;
    auto mode = [&](bool bf16) { return bf16 ? GemmMode{true, &bf16_params_} : GemmMode{}; };
    // A layer's weight gradients are bf16 where weight_gradients is on and so is the layer's part
    // (for an LSTM: either of its products).
    auto layer = [&](bool data, bool recurrent) {
      return LayerGemm{mode(data), mode(recurrent), mode(on.weight_gradients && (data || recurrent))};
    };
    g.encoders = layer(on.encoders, on.encoders);
    g.lstm = layer(on.lstm_input, on.lstm_recurrent);
    g.critic_lstm = layer(on.critic && on.lstm_input, on.critic && on.lstm_recurrent);
    g.actor_head = layer(on.actor_head, on.actor_head);
    g.critic_head = layer(on.critic, on.critic);
  }
  return g;
}

template <typename T>
void PolicyNetT<T>::Act(const ActInput& in, const ActOutput& out, ActMode mode, Rng* rng) {
  const PartGemm gemm = PrepareGemm();
  Workspace& ws = *act_ws_;
  const int64_t K = in.k, S = cfg_.state_size(), A = cfg_.n_actions;
  Forward(in.obs, in.episode_start, in.h, in.c, 1, K, gemm, ws);
  const T* h = cfg_.critic_lstm ? ws.final_h.data() : ws.h.data();
  const T* c = cfg_.critic_lstm ? ws.final_c.data() : ws.c.data();
  std::copy(h, h + K * S, out.h);
  std::copy(c, c + K * S, out.c);
  std::vector<T> logp_all(static_cast<size_t>(K * A));  // [K, A]
  LogSoftmax<T>(K, A, ws.logits.data(), logp_all.data());
  for (int64_t i = 0; i < K; ++i) {
    const T* lp = logp_all.data() + i * A;
    const int32_t a = mode == ActMode::kSample ? SampleCategorical<T>(lp, A, *rng) : ArgmaxCategorical<T>(lp, A);
    if (out.action) out.action[i] = a;
    if (out.logp) out.logp[i] = static_cast<float>(lp[a]);
    if (out.value) out.value[i] = static_cast<float>(ws.values[i]);
    if (out.logits)
      for (int64_t j = 0; j < A; ++j) out.logits[i * A + j] = static_cast<float>(ws.logits[i * A + j]);
  }
}

template <typename T>
void PolicyNetT<T>::Evaluate(const SequenceInput& in) {
  const PartGemm gemm = PrepareGemm();
  last_ = in;
  Forward(in.obs, in.episode_start, in.h0, in.c0, in.steps, in.batch, gemm, *train_ws_);
}

template <typename T>
const T* PolicyNetT<T>::logits() const {
  return train_ws_->logits.data();
}
template <typename T>
const T* PolicyNetT<T>::values() const {
  return train_ws_->values.data();
}
template <typename T>
const T* PolicyNetT<T>::final_h() const {
  if (cfg_.critic_lstm) return train_ws_->final_h.data();
  return train_ws_->h.data() + (train_ws_->steps - 1) * train_ws_->batch * cfg_.lstm_hidden;
}
template <typename T>
const T* PolicyNetT<T>::final_c() const {
  if (cfg_.critic_lstm) return train_ws_->final_c.data();
  return train_ws_->c.data() + (train_ws_->steps - 1) * train_ws_->batch * cfg_.lstm_hidden;
}

template <typename T>
void PolicyNetT<T>::Backward(const T* dlogits, const T* dvalues) {
  const PartGemm gemm = PrepareGemm();
  Workspace& ws = *train_ws_;
  const SequenceInput& in = last_;
  const PolicyNetConfig& cfg = cfg_;
  const EncoderShapes e = MakeEncoderShapes(cfg);
  const int64_t N = in.steps * in.batch, F = cfg.encoder_features, E = cfg.action_features,
                V = cfg.action_vector_size;
  const int64_t H = cfg.lstm_hidden, A = cfg.n_actions, X = cfg.concat_features();
  const T* P = params_.data();
  T* G = grads_.data();
  auto zeroed = [](AlignedVector<T>& v, int64_t n) {
    T* p = Reserve(v, n);
    std::fill(p, p + n, T(0));
    return p;
  };

  // Heads (in reverse of the forward: critic, then actor). The critic's goes into its own LSTM's
  // output gradient when it has one, nowhere when it is detached, else into the shared dh.
  T* dh = zeroed(ws.dh, N * H);
  T* dh_critic = cfg.critic_lstm ? zeroed(ws.dh_critic, N * H) : cfg.critic_detached ? nullptr : dh;
  const T* critic_in = cfg.critic_lstm ? ws.ch.data() : ws.h.data();
  if (dvalues)
    HeadBackward(off_->critic, 1, N, critic_in, ws.critic_first.data(), ws.critic_hidden.data(), dvalues,
                 gemm.critic_head, ws, dh_critic);
  if (dlogits)
    HeadBackward(off_->actor, A, N, ws.h.data(), ws.actor_first.data(), ws.actor_hidden.data(), dlogits,
                 gemm.actor_head, ws, dh);

  // LSTMs (critic, then actor), both into the concatenated input.
  T* dx = zeroed(ws.dx, N * X);
  T* dgates = Reserve(ws.dgates, N * 4 * H);
  if (cfg.critic_lstm) {
    // critic_trains_encoders false: no input gradient, so the value loss stops at the critic's LSTM.
    const auto& o = off_->critic_lstm;
    LstmBackward<T>({X, H}, in.steps, in.batch, ws.x.data(), in.episode_start, P + o.wih, P + o.whh,
                    ws.critic_lstm(), dh_critic, dgates, cfg.critic_trains_encoders ? dx : nullptr, G + o.wih,
                    G + o.whh, G + o.bih, G + o.bhh, nullptr, nullptr, gemm.critic_lstm);
  }
  const auto& lo = off_->lstm;
  LstmBackward<T>({X, H}, in.steps, in.batch, ws.x.data(), in.episode_start, P + lo.wih, P + lo.whh, ws.lstm(), dh,
                  dgates, dx, G + lo.wih, G + lo.whh, G + lo.bih, G + lo.bhh, nullptr, nullptr, gemm.lstm);

  // Split, into the branches that exist.
  const ObservationInputs& inputs = cfg.inputs;
  T* d_feat[PolicyNetConfig::kImages] = {nullptr, nullptr, nullptr};
  std::vector<T*> dparts;
  std::vector<int64_t> widths;
  for (int k = 0; k < PolicyNetConfig::kImages; ++k) {
    if (!inputs.image[k]) continue;
    d_feat[k] = zeroed(ws.d_feat[k], N * F);
    dparts.push_back(d_feat[k]);
    widths.push_back(F);
  }
  T* d_emb = inputs.action_vector ? zeroed(ws.d_emb, N * E) : nullptr;
  if (d_emb) {
    dparts.push_back(d_emb);
    widths.push_back(E);
  }
  ConcatBackward<T>(N, dparts, widths, dx);

  // Action embedding (its input is an observation: no input gradient).
  if (d_emb) {
    ReluBackward<T>(N * E, ws.emb.data(), d_emb);
    LinearBackward<T>({V, E}, N, ws.av.data(), P + off_->emb_w, d_emb, nullptr, G + off_->emb_w, G + off_->emb_b,
                      gemm.encoders);
  }

  // Encoders, last first.
  const T scale = T(1) / T(255);
  // a1 and a2 as the forward stored them: T or Bf16 (ws.bf16_acts).
  auto encoder_backward = [&](int k, const auto* a1, const auto* a2) {
    const auto& o = off_->enc[k];
    const LayerGemm& g = gemm.encoders;
    ReluBackward<T>(N * F, ws.feat[k].data(), d_feat[k]);
    T* d_a3 = zeroed(ws.d_a3, N * e.c3.out_size());
    LinearBackward<T>(e.fc, N, ws.a3[k].data(), P + o.fcw, d_feat[k], d_a3, G + o.fcw, G + o.fcb, g);
    ReluBackward<T>(N * e.c3.out_size(), ws.a3[k].data(), d_a3);
    T* d_a2 = zeroed(ws.d_a2, N * e.c2.out_size());
    Conv2dBackward<T>(e.c3, N, a2, e.c2.out_size(), T(1), P + o.c3w, d_a3, G + o.c3w, G + o.c3b, d_a2, g);
    ReluBackward(N * e.c2.out_size(), a2, d_a2);
    T* d_a1 = zeroed(ws.d_a1, N * e.c1.out_size());
    Conv2dBackward<T>(e.c2, N, a1, e.c1.out_size(), T(1), P + o.c2w, d_a2, G + o.c2w, G + o.c2b, d_a1, g);
    ReluBackward(N * e.c1.out_size(), a1, d_a1);
    Conv2dBackward<T, uint8_t>(e.c1, N, in.obs.images[k], in.obs.image_stride, scale, P + o.c1w, d_a1, G + o.c1w,
                               G + o.c1b, nullptr, g);
  };
  for (int k = PolicyNetConfig::kImages - 1; k >= 0; --k) {
    if (!inputs.image[k]) continue;
    if constexpr (std::is_same_v<T, float>) {
      if (ws.bf16_acts) {
        encoder_backward(k, ws.a1_bf16[k].data(), ws.a2_bf16[k].data());
        continue;
      }
    }
    encoder_backward(k, ws.a1[k].data(), ws.a2[k].data());
  }
}

template <typename T>
int64_t PolicyNetT<T>::workspace_bytes() const {
  return act_ws_->bytes() + train_ws_->bytes();
}

template class PolicyNetT<float>;
template class PolicyNetT<double>;

}  // namespace qs::nn
