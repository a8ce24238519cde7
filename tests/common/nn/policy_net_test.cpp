// PolicyNet: layout, initialisation, Act against Evaluate, and the whole network's gradient
// against finite differences (double, reduced widths).
#include "common/nn/policy_net.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "common/error.h"
#include "tests/common/nn/gradcheck.h"

namespace qs::nn {
namespace {

using qs::testing::CheckGradient;
using qs::testing::Dot;
using qs::testing::GradientMatches;
using qs::testing::RandomVector;

// Small enough for finite differences over every parameter; 44x44 images leave 2x2 after conv3,
// so the flatten order is exercised.
PolicyNetConfig TinyConfig() {
  PolicyNetConfig c;
  c.image_size = 44;
  c.conv1_channels = 2;
  c.conv2_channels = 3;
  c.conv3_channels = 4;
  c.encoder_features = 5;
  c.action_features = 3;
  c.lstm_hidden = 4;
  c.head_hidden = 3;
  c.init_seed = 11;
  return c;
}

// The head and critic options (NetworkConfig.head_hidden_first, critic_lstm) and the observation
// switches of the ablation study (use_depth, use_local_map, use_global_map, use_action_vector) on
// the tiny network.
struct Variant {
  const char* name;
  int64_t head_hidden_first;
  bool critic_lstm;
  ObservationInputs inputs;
};
ObservationInputs Without(bool depth, bool local, bool global, bool action) {
  ObservationInputs in;
  in.image[0] = !depth;
  in.image[1] = !local;
  in.image[2] = !global;
  in.action_vector = !action;
  return in;
}
const Variant kVariants[] = {{"Shared", 0, false, {}},
                             {"FirstHeadLayer", 3, false, {}},
                             {"CriticLstm", 0, true, {}},
                             {"Both", 4, true, {}},
                             {"NoDepth", 4, true, Without(true, false, false, false)},
                             {"NoLocalMap", 0, false, Without(false, true, false, false)},
                             {"NoEntropyMaps", 4, true, Without(false, true, true, false)},
                             {"NoActionVector", 4, true, Without(false, false, false, true)},
                             {"ActionVectorOnly", 0, false, Without(true, true, true, false)}};

PolicyNetConfig TinyConfig(const Variant& v) {
  PolicyNetConfig c = TinyConfig();
  c.head_hidden_first = v.head_hidden_first;
  c.critic_lstm = v.critic_lstm;
  c.inputs = v.inputs;
  return c;
}

class PolicyNetVariantTest : public ::testing::TestWithParam<Variant> {};
INSTANTIATE_TEST_SUITE_P(Options, PolicyNetVariantTest, ::testing::ValuesIn(kVariants),
                         [](const ::testing::TestParamInfo<Variant>& i) { return std::string(i.param.name); });

struct Inputs {
  int64_t steps, batch, n;
  std::vector<uint8_t> obs;    // [N, C, S, S], the images the network reads
  std::vector<float> av;       // [N, V]
  std::vector<uint8_t> starts; // [N]
  Inputs(const PolicyNetConfig& c, int64_t steps_, int64_t batch_, Rng& rng) : steps(steps_), batch(batch_) {
    n = steps * batch;
    obs.resize(n * c.inputs.channels() * c.image_size * c.image_size);
    for (auto& v : obs) v = static_cast<uint8_t>(rng.Below(256));
    av.resize(n * c.action_vector_size);
    for (auto& v : av) v = static_cast<float>(rng.Uniform());
    starts.assign(n, 0);
    if (batch > 1) starts[0 * batch + 1] = 1;
    if (steps > 2) starts[2 * batch + 0] = 1;
  }
};

TEST(PolicyNetTest, ThesisLayout) {
  PolicyNet net(PolicyNetConfig{});
  const ParamLayout& l = net.layout();
  EXPECT_EQ(l.Find("depth.conv1.weight").shape, (Shape{32, 8, 8, 1}));
  EXPECT_EQ(l.Find("local.conv2.weight").shape, (Shape{64, 4, 4, 32}));
  EXPECT_EQ(l.Find("global.conv3.weight").shape, (Shape{64, 3, 3, 64}));
  EXPECT_EQ(l.Find("depth.fc.weight").shape, (Shape{256, 3136}));
  EXPECT_EQ(l.Find("action.fc.weight").shape, (Shape{64, 9}));
  EXPECT_EQ(l.Find("lstm.weight_ih").shape, (Shape{1024, 832}));
  EXPECT_EQ(l.Find("lstm.weight_hh").shape, (Shape{1024, 256}));
  EXPECT_EQ(l.Find("actor.out.weight").shape, (Shape{6, 64}));
  EXPECT_EQ(l.Find("critic.out.weight").shape, (Shape{1, 64}));
  // 3 x (2,080 + 32,832 + 36,928 + 803,072) + 640 + 1,116,160 + 16,838 + 16,513.
  EXPECT_EQ(net.num_params(), 3774887);
  int64_t end = 0;
  for (const auto& t : l.tensors()) {
    EXPECT_EQ(t.offset, end) << t.name;
    end += t.size();
  }
  EXPECT_EQ(end, net.num_params());
}

// The thesis read as Stable-Baselines3 builds it (docs/network.md): heads 256-64, a critic LSTM.
TEST(PolicyNetTest, ThesisReadingLayout) {
  PolicyNetConfig cfg;
  cfg.head_hidden_first = 256;
  cfg.critic_lstm = true;
  PolicyNet net(cfg);
  const ParamLayout& l = net.layout();
  EXPECT_EQ(l.Find("critic_lstm.weight_ih").shape, (Shape{1024, 832}));
  EXPECT_EQ(l.Find("actor.fc0.weight").shape, (Shape{256, 256}));
  EXPECT_EQ(l.Find("actor.fc1.weight").shape, (Shape{64, 256}));
  EXPECT_EQ(l.Find("critic.fc0.weight").shape, (Shape{256, 256}));
  EXPECT_EQ(cfg.state_size(), 512);
  // + a second LSTM (1,116,160) + two 256x256 layers with biases (2 x 65,792).
  EXPECT_EQ(net.num_params(), 3774887 + 1116160 + 2 * 65792);
  // The shared network's tensors keep their names and order: its layout hash does not move.
  EXPECT_NE(net.layout().Hash(), PolicyNet(PolicyNetConfig{}).layout().Hash());
}

// An ablated input has no branch: no tensors, a narrower LSTM input, another layout hash. The
// tensors that remain keep their names and shapes.
TEST(PolicyNetTest, AblatedInputsHaveNoBranch) {
  const PolicyNet full(PolicyNetConfig{});
  PolicyNetConfig no_depth_cfg;
  no_depth_cfg.inputs.image[0] = false;
  const PolicyNet no_depth(no_depth_cfg);
  EXPECT_EQ(no_depth_cfg.concat_features(), 2 * 256 + 64);
  EXPECT_THROW(no_depth.layout().Find("depth.conv1.weight"), LayoutError);
  EXPECT_THROW(no_depth.layout().Find("depth.fc.bias"), LayoutError);
  EXPECT_EQ(no_depth.layout().Find("local.fc.weight").shape, (Shape{256, 3136}));
  EXPECT_EQ(no_depth.layout().Find("lstm.weight_ih").shape, (Shape{1024, 576}));
  // One encoder (874,912) fewer, and 256 LSTM input columns x 1,024 gate rows.
  EXPECT_EQ(no_depth.num_params(), 3774887 - 874912 - 256 * 1024);
  EXPECT_NE(no_depth.layout().Hash(), full.layout().Hash());

  PolicyNetConfig no_action_cfg;
  no_action_cfg.inputs.action_vector = false;
  const PolicyNet no_action(no_action_cfg);
  EXPECT_THROW(no_action.layout().Find("action.fc.weight"), LayoutError);
  EXPECT_EQ(no_action.layout().Find("lstm.weight_ih").shape, (Shape{1024, 768}));
  EXPECT_EQ(no_action.num_params(), 3774887 - 640 - 64 * 1024);
  EXPECT_NE(no_action.layout().Hash(), full.layout().Hash());
  EXPECT_NE(no_action.layout().Hash(), no_depth.layout().Hash());
}

// Two networks with the same tensors and parameters that differ only in where gradients go
// (critic_detached, critic_trains_encoders), evaluated on the same sequence, with random output
// gradients to back-propagate: Grads(net, dl, dv) is the parameter gradient of either.
struct GradientRouting {
  PolicyNetT<double> reference, variant;
  Inputs in;
  std::vector<double> h0, c0, r_logits, r_values;
  GradientRouting(const PolicyNetConfig& ref_cfg, const PolicyNetConfig& variant_cfg, Rng& rng)
      : reference(ref_cfg), variant(variant_cfg), in(ref_cfg, 3, 2, rng) {
    for (int64_t i = 0; i < reference.num_params(); ++i)
      reference.params()[i] = reference.params()[i] * 1.5 + rng.Uniform(-0.1, 0.1);
    std::copy(reference.params(), reference.params() + reference.num_params(), variant.params());
    const int64_t H = ref_cfg.state_size();
    h0 = RandomVector(in.batch * H, rng);
    c0 = RandomVector(in.batch * H, rng);
    r_logits = RandomVector(in.n * ref_cfg.n_actions, rng);
    r_values = RandomVector(in.n, rng);
    const PolicyNetT<double>::SequenceInput seq{PackedObs(in.obs.data(), in.av.data(), ref_cfg.image_size),
                                                in.starts.data(), h0.data(), c0.data(), in.steps, in.batch};
    reference.Evaluate(seq);
    variant.Evaluate(seq);
  }
  static std::vector<double> Grads(PolicyNetT<double>& net, const double* dl, const double* dv) {
    net.ZeroGrad();
    net.Backward(dl, dv);
    return std::vector<double>(net.grads(), net.grads() + net.num_params());
  }
};

// critic_detached: the same function as the shared network, but the value loss trains only the
// critic head: every other tensor's gradient is the policy's alone.
TEST(PolicyNetTest, DetachedCriticTrainsOnlyItsHeadFromTheValue) {
  PolicyNetConfig cfg = TinyConfig();
  cfg.head_hidden_first = 3;
  PolicyNetConfig detached_cfg = cfg;
  detached_cfg.critic_detached = true;
  Rng rng(21);
  GradientRouting t(cfg, detached_cfg, rng);
  PolicyNetT<double>&shared = t.reference, &detached = t.variant;
  ASSERT_EQ(shared.layout().Hash(), detached.layout().Hash());  // same tensors: weights exchange
  for (int64_t i = 0; i < t.in.n; ++i) EXPECT_EQ(shared.values()[i], detached.values()[i]);
  for (int64_t i = 0; i < t.in.n * cfg.n_actions; ++i) EXPECT_EQ(shared.logits()[i], detached.logits()[i]);
  const auto both = t.Grads(detached, t.r_logits.data(), t.r_values.data());
  const auto policy = t.Grads(detached, t.r_logits.data(), nullptr);
  const auto value = t.Grads(detached, nullptr, t.r_values.data());
  for (const auto& tensor : detached.layout().tensors()) {
    const bool critic = tensor.name.rfind("critic.", 0) == 0;
    double value_elsewhere = 0, mismatch = 0;
    for (int64_t i = tensor.offset; i < tensor.offset + tensor.size(); ++i) {
      mismatch = std::max(mismatch, std::abs(both[i] - (critic ? value[i] : policy[i])));
      if (!critic) value_elsewhere = std::max(value_elsewhere, std::abs(value[i]));
    }
    EXPECT_LT(mismatch, 1e-12) << tensor.name;
    EXPECT_EQ(value_elsewhere, 0.0) << tensor.name << " received value gradient through the detached LSTM";
  }
  // And the shared network does pass it on: the check above could not hold there.
  const auto shared_value = t.Grads(shared, nullptr, t.r_values.data());
  const ParamTensor& lstm = shared.layout().Find("lstm.weight_ih");
  double g = 0;
  for (int64_t i = lstm.offset; i < lstm.offset + lstm.size(); ++i) g = std::max(g, std::abs(shared_value[i]));
  EXPECT_GT(g, 0.0);
}

// critic_trains_encoders false (with critic_lstm): the same function, the critic's own LSTM and
// head still train on the value loss, but nothing before the LSTMs does: the encoders' gradient is
// the policy's alone.
TEST(PolicyNetTest, ACriticThatDoesNotTrainTheEncodersStopsAtItsLstm) {
  PolicyNetConfig cfg = TinyConfig();
  cfg.critic_lstm = true;
  PolicyNetConfig kept_cfg = cfg;
  kept_cfg.critic_trains_encoders = false;
  Rng rng(22);
  GradientRouting t(cfg, kept_cfg, rng);
  PolicyNetT<double>&shared = t.reference, &kept = t.variant;
  ASSERT_EQ(shared.layout().Hash(), kept.layout().Hash());  // same tensors: weights exchange
  for (int64_t i = 0; i < t.in.n; ++i) EXPECT_EQ(shared.values()[i], kept.values()[i]);
  const auto both = t.Grads(kept, t.r_logits.data(), t.r_values.data());
  const auto policy = t.Grads(kept, t.r_logits.data(), nullptr);
  const auto value = t.Grads(kept, nullptr, t.r_values.data());
  const auto shared_value = t.Grads(shared, nullptr, t.r_values.data());
  for (const auto& tensor : kept.layout().tensors()) {
    const std::string& name = tensor.name;
    const bool critic = name.rfind("critic.", 0) == 0 || name.rfind("critic_lstm.", 0) == 0;
    const bool actor_side = name.rfind("actor.", 0) == 0 || name.rfind("lstm.", 0) == 0;
    double mismatch = 0, value_in_encoders = 0, shared_in_encoders = 0, critic_vs_shared = 0;
    for (int64_t i = tensor.offset; i < tensor.offset + tensor.size(); ++i) {
      mismatch = std::max(mismatch, std::abs(both[i] - (critic ? value[i] : policy[i])));
      if (!critic) value_in_encoders = std::max(value_in_encoders, std::abs(value[i]));
      if (!critic && !actor_side) shared_in_encoders = std::max(shared_in_encoders, std::abs(shared_value[i]));
      if (critic) critic_vs_shared = std::max(critic_vs_shared, std::abs(value[i] - shared_value[i]));
    }
    EXPECT_LT(mismatch, 1e-12) << name;
    EXPECT_EQ(value_in_encoders, 0.0) << name << " received value gradient past the critic's LSTM";
    EXPECT_EQ(critic_vs_shared, 0.0) << name << ": the critic's own gradient must not change";
    // And the default passes it on into the encoders: the checks above could not hold there.
    if (!critic && !actor_side) EXPECT_GT(shared_in_encoders, 0.0) << name;
  }
}

// CountParameters (what ValidateNetwork bounds before anything is allocated) is the layout's size.
TEST(PolicyNetTest, CountParametersMatchesTheLayoutAndHugeNetworksAreRefused) {
  NetworkConfig thesis;
  EXPECT_EQ(CountParameters(thesis), PolicyNet(FromProto(thesis)).num_params());
  NetworkConfig small;
  small.set_image_size(40);
  small.set_conv1_channels(3);
  small.set_conv2_channels(5);
  small.set_conv3_channels(2);
  small.set_encoder_features(7);
  small.set_action_features(4);
  small.set_lstm_hidden(6);
  small.set_head_hidden(5);
  small.set_n_actions(3);
  EXPECT_EQ(CountParameters(small), PolicyNet(FromProto(small)).num_params());
  for (const Variant& v : kVariants) {
    small.set_head_hidden_first(static_cast<int32_t>(v.head_hidden_first));
    small.set_critic_lstm(v.critic_lstm);
    small.set_use_depth(v.inputs.depth());
    small.set_use_local_map(v.inputs.local_map());
    small.set_use_global_map(v.inputs.global_map());
    small.set_use_action_vector(v.inputs.action_vector);
    EXPECT_EQ(CountParameters(small), PolicyNet(FromProto(small)).num_params()) << v.name;
  }
  small.set_use_depth(false);
  small.set_use_local_map(false);
  small.set_use_global_map(false);
  small.set_use_action_vector(false);  // a network that reads nothing
  EXPECT_THROW(ValidateNetwork(small), ConfigError);
  small.set_use_depth(true);
  small.set_use_local_map(true);
  small.set_use_global_map(true);
  small.set_use_action_vector(true);
  small.set_critic_lstm(true);
  small.set_critic_detached(true);  // exclusive: nothing to detach from
  EXPECT_THROW(ValidateNetwork(small), ConfigError);
  small.set_critic_lstm(false);
  EXPECT_EQ(CountParameters(small), PolicyNet(FromProto(small)).num_params());
  small.set_critic_detached(false);
  small.set_critic_trains_encoders(false);  // needs a critic LSTM to stop at
  EXPECT_THROW(ValidateNetwork(small), ConfigError);
  small.set_critic_lstm(true);
  EXPECT_NO_THROW(ValidateNetwork(small));
  NetworkConfig huge;  // every width within its range; 10^11 parameters together
  huge.set_image_size(1024);
  huge.set_conv3_channels(1024);
  huge.set_encoder_features(8192);
  EXPECT_THROW(ValidateNetwork(huge), ConfigError);
}

TEST(PolicyNetTest, LayoutHashDependsOnShapesOnly) {
  PolicyNetConfig a = TinyConfig(), b = TinyConfig(), c = TinyConfig();
  b.init_seed = 99;
  c.lstm_hidden = 5;
  PolicyNetT<float> na(a), nb(b), nc(c);
  EXPECT_EQ(na.layout().Hash(), nb.layout().Hash());
  EXPECT_NE(na.layout().Hash(), nc.layout().Hash());
}

TEST(PolicyNetTest, InitialisationIsOrthogonalDeterministicWithZeroBiases) {
  PolicyNet a(PolicyNetConfig{});
  auto gram_check = [&](const std::string& name, double gain) {
    const ParamTensor& t = a.layout().Find(name);
    const int64_t rows = t.shape[0], cols = t.size() / rows;
    Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> w(a.params() + t.offset,
                                                                                             rows, cols);
    const Eigen::MatrixXd wd = w.cast<double>() / gain;
    const Eigen::MatrixXd g = rows <= cols ? Eigen::MatrixXd(wd * wd.transpose()) : Eigen::MatrixXd(wd.transpose() * wd);
    const double err = (g - Eigen::MatrixXd::Identity(g.rows(), g.cols())).cwiseAbs().maxCoeff();
    EXPECT_LT(err, 1e-4) << name;
  };
  gram_check("depth.conv1.weight", std::sqrt(2.0));
  gram_check("global.fc.weight", std::sqrt(2.0));
  gram_check("lstm.weight_ih", 1.0);
  gram_check("actor.fc1.weight", std::sqrt(2.0));
  gram_check("actor.out.weight", 0.01);
  gram_check("critic.out.weight", 1.0);
  for (const auto& t : a.layout().tensors())
    if (t.shape.size() == 1)
      for (int64_t i = 0; i < t.size(); ++i) ASSERT_EQ(a.params()[t.offset + i], 0.0f) << t.name;
  // The three encoders have separate, different weights.
  const auto& d = a.layout().Find("depth.conv2.weight");
  const auto& l = a.layout().Find("local.conv2.weight");
  EXPECT_FALSE(std::equal(a.params() + d.offset, a.params() + d.offset + d.size(), a.params() + l.offset));
}

// network.init "pytorch": torch.nn's reset_parameters() on the thesis network with the SB3 heads
// and the critic LSTM. Each tensor is uniform within its bound (1/√fan_in; 1/√H for the LSTMs;
// a bias that of its weight), fills it (max near the bound, standard deviation bound/√3), and the
// biases are not zero.
TEST(PolicyNetTest, PytorchInitialisationIsUniformWithinEachLayersBound) {
  PolicyNetConfig cfg;
  cfg.head_hidden_first = 256;
  cfg.critic_lstm = true;
  cfg.init = PolicyNetConfig::Init::kPytorch;
  PolicyNet a(cfg);
  auto check = [&](const std::string& name, double bound) {
    const ParamTensor& t = a.layout().Find(name);
    double max_abs = 0, sum2 = 0;
    for (int64_t i = 0; i < t.size(); ++i) {
      const double v = a.params()[t.offset + i];
      max_abs = std::max(max_abs, std::abs(v));
      sum2 += v * v;
    }
    EXPECT_LE(max_abs, bound) << name;
    EXPECT_GT(max_abs, t.size() >= 50 ? 0.9 * bound : 0.0) << name;  // a 1-element bias: only not zero
    if (t.size() >= 1000) EXPECT_NEAR(std::sqrt(sum2 / t.size()), bound / std::sqrt(3.0), 0.05 * bound) << name;
  };
  check("depth.conv1.weight", 1 / std::sqrt(8.0 * 8 * 1));   // [32, 8, 8, 1]: fan-in 64
  check("depth.conv1.bias", 1 / std::sqrt(8.0 * 8 * 1));
  check("global.conv3.weight", 1 / std::sqrt(3.0 * 3 * 64));
  check("local.fc.weight", 1 / std::sqrt(static_cast<double>(a.layout().Find("local.fc.weight").shape[1])));
  check("action.fc.bias", 1 / std::sqrt(9.0));
  for (const char* lstm : {"lstm.weight_ih", "lstm.weight_hh", "lstm.bias_ih", "critic_lstm.bias_hh"})
    check(lstm, 1 / std::sqrt(256.0));
  check("actor.fc0.weight", 1 / std::sqrt(256.0));
  check("actor.out.weight", 1 / std::sqrt(64.0));
  check("critic.out.bias", 1 / std::sqrt(64.0));
  // Orthogonal (the default) and PyTorch's differ; both follow the seed.
  PolicyNetConfig orth = cfg;
  orth.init = PolicyNetConfig::Init::kOrthogonal;
  PolicyNet o(orth), again(cfg);
  EXPECT_FALSE(std::equal(a.params(), a.params() + a.num_params(), o.params()));
  EXPECT_TRUE(std::equal(a.params(), a.params() + a.num_params(), again.params()));
}

TEST(PolicyNetTest, InitialisationIsDeterministicFromTheSeed) {
  PolicyNet a(TinyConfig()), b(TinyConfig());
  EXPECT_TRUE(std::equal(a.params(), a.params() + a.num_params(), b.params()));
  PolicyNetConfig other = TinyConfig();
  other.init_seed = 2;
  PolicyNet c(other);
  EXPECT_FALSE(std::equal(a.params(), a.params() + a.num_params(), c.params()));
  // Re-initialising with the same seed restores the same values.
  c.Initialize(TinyConfig().init_seed);
  EXPECT_TRUE(std::equal(a.params(), a.params() + a.num_params(), c.params()));
}

TEST_P(PolicyNetVariantTest, ActStepByStepReproducesEvaluate) {
  const PolicyNetConfig cfg = TinyConfig(GetParam());
  PolicyNet net(cfg);
  Rng rng(12);
  // Nonzero biases, so that a dropped bias would show.
  for (int64_t i = 0; i < net.num_params(); ++i) net.params()[i] += static_cast<float>(rng.Uniform(-0.05, 0.05));
  Inputs in(cfg, 5, 3, rng);
  const int64_t H = cfg.state_size(), A = cfg.n_actions, B = in.batch, S = cfg.image_size;
  std::vector<float> h0(B * H), c0(B * H);
  for (auto& v : h0) v = static_cast<float>(rng.Uniform(-1, 1));
  for (auto& v : c0) v = static_cast<float>(rng.Uniform(-1, 1));
  const int64_t C = cfg.inputs.channels();
  PolicyNet::SequenceInput seq{PackedObs(in.obs.data(), in.av.data(), S, cfg.inputs), in.starts.data(), h0.data(),
                               c0.data(), in.steps, B};
  net.Evaluate(seq);
  std::vector<float> h = h0, c = c0, logits(B * A), logp(B), value(B);
  std::vector<int32_t> action(B);
  Rng act_rng(13);
  for (int64_t t = 0; t < in.steps; ++t) {
    const int64_t row = t * B;
    PolicyNet::ActInput ai{PackedObs(in.obs.data() + row * C * S * S, in.av.data() + row * cfg.action_vector_size, S,
                                     cfg.inputs),
                           in.starts.data() + row, h.data(), c.data(), B};
    net.Act(ai, {h.data(), c.data(), action.data(), logp.data(), value.data(), logits.data()}, ActMode::kSample,
            &act_rng);
    for (int64_t b = 0; b < B; ++b) {
      EXPECT_NEAR(value[b], net.values()[row + b], 1e-5) << "t " << t << " b " << b;
      for (int64_t j = 0; j < A; ++j) EXPECT_NEAR(logits[b * A + j], net.logits()[(row + b) * A + j], 1e-5);
      // logp is the log-softmax of the logits at the sampled action.
      double z = 0;
      for (int64_t j = 0; j < A; ++j) z += std::exp(double(logits[b * A + j]));
      EXPECT_NEAR(logp[b], logits[b * A + action[b]] - std::log(z), 1e-5);
    }
  }
  for (int64_t i = 0; i < B * H; ++i) {
    EXPECT_NEAR(h[i], net.final_h()[i], 1e-5);
    EXPECT_NEAR(c[i], net.final_c()[i], 1e-5);
  }
}

TEST_P(PolicyNetVariantTest, FloatAgreesWithDouble) {
  const PolicyNetConfig cfg = TinyConfig(GetParam());
  PolicyNetT<float> f(cfg);
  PolicyNetT<double> d(cfg);
  for (int64_t i = 0; i < f.num_params(); ++i) d.params()[i] = f.params()[i];
  Rng rng(14);
  Inputs in(cfg, 3, 2, rng);
  const int64_t H = cfg.state_size();
  std::vector<float> h0f(2 * H, 0.1f), c0f(2 * H, -0.2f);
  std::vector<double> h0d(h0f.begin(), h0f.end()), c0d(c0f.begin(), c0f.end());
  const ObsView obs = PackedObs(in.obs.data(), in.av.data(), cfg.image_size, cfg.inputs);
  f.Evaluate({obs, in.starts.data(), h0f.data(), c0f.data(), in.steps, in.batch});
  d.Evaluate({obs, in.starts.data(), h0d.data(), c0d.data(), in.steps, in.batch});
  for (int64_t i = 0; i < in.n * cfg.n_actions; ++i) EXPECT_NEAR(f.logits()[i], d.logits()[i], 1e-5);
  for (int64_t i = 0; i < in.n; ++i) EXPECT_NEAR(f.values()[i], d.values()[i], 1e-5);
}

TEST_P(PolicyNetVariantTest, WholeNetworkGradientMatchesFiniteDifferences) {
  const PolicyNetConfig cfg = TinyConfig(GetParam());
  PolicyNetT<double> net(cfg);
  Rng rng(15);
  // Move the biases off zero and scale weights up a little, so that ReLUs are neither all dead
  // nor all alive and every tensor receives gradient.
  for (int64_t i = 0; i < net.num_params(); ++i) net.params()[i] = net.params()[i] * 1.5 + rng.Uniform(-0.1, 0.1);
  Inputs in(cfg, 3, 2, rng);
  const int64_t H = cfg.state_size(), A = cfg.n_actions;
  const auto h0 = RandomVector(in.batch * H, rng), c0 = RandomVector(in.batch * H, rng);
  const auto r_logits = RandomVector(in.n * A, rng), r_values = RandomVector(in.n, rng);
  const PolicyNetT<double>::SequenceInput seq{PackedObs(in.obs.data(), in.av.data(), cfg.image_size, cfg.inputs),
                                              in.starts.data(), h0.data(), c0.data(), in.steps, in.batch};
  auto loss = [&] {
    net.Evaluate(seq);
    return Dot(r_logits, net.logits()) + Dot(r_values, net.values());
  };
  loss();
  net.ZeroGrad();
  net.Backward(r_logits.data(), r_values.data());
  const std::vector<double> analytic(net.grads(), net.grads() + net.num_params());
  for (const auto& t : net.layout().tensors()) {
    std::vector<int64_t> idx;
    for (int64_t i = 0; i < t.size(); ++i) idx.push_back(t.offset + i);
    const auto res = CheckGradient(net.params(), net.num_params(), analytic.data(), loss, idx);
    EXPECT_TRUE(GradientMatches(t.name, res));
    EXPECT_GT(res.nonzero, 0) << t.name << " received no gradient at all: the check would be vacuous";
  }
  // Backward accumulates: a second call doubles the gradient.
  net.Backward(r_logits.data(), r_values.data());
  for (int64_t i = 0; i < net.num_params(); ++i) ASSERT_NEAR(net.grads()[i], 2 * analytic[i], 1e-12);
}

}  // namespace
}  // namespace qs::nn
