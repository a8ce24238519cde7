// Our network, loss, gradients and optimiser against PyTorch (tests/reference/golden_policy.bin,
// golden_policy_sb3.bin for the network with a first head layer and a critic LSTM, and
// golden_policy_no_depth.bin for that one without its depth branch, the depth ablation; written by
// tests/reference/torch_reference.py in float64; see docs/network.md to regenerate).
// Every tensor is compared and a mismatch names it; nothing here can pass silently.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "common/nn/policy_net.h"
#include "learner/optim/adam.h"
#include "learner/optim/grad_clip.h"
#include "learner/ppo/ppo_loss.h"
#include "tests/common/nn/tensor_file.h"
#include "tests/reference/reference_config.h"

namespace qs {
namespace {

using testing::TensorFile;

// A golden file and the network it was made for.
struct GoldenCase {
  const char* name;
  const char* file;
  nn::PolicyNetConfig (*config)();
};
const GoldenCase kCases[] = {{"Shared", "golden_policy.bin", testing::ReferenceConfig},
                             {"Sb3HeadsAndCriticLstm", "golden_policy_sb3.bin", testing::ReferenceSb3Config},
                             {"Sb3WithoutDepth", "golden_policy_no_depth.bin", testing::ReferenceNoDepthConfig}};

class GoldenTest : public ::testing::TestWithParam<GoldenCase> {};
INSTANTIATE_TEST_SUITE_P(Networks, GoldenTest, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<GoldenCase>& i) { return std::string(i.param.name); });

const TensorFile& Golden(const std::string& file) {
  static std::map<std::string, TensorFile> files;
  auto it = files.find(file);
  if (it == files.end())
    it = files.emplace(file, testing::ReadTensorFile(std::string(QS_SOURCE_DIR) + "/tests/reference/" + file)).first;
  return it->second;
}

template <typename T = float>
std::vector<T> Get(const std::string& file, const std::string& name) {
  const auto it = Golden(file).find(name);
  if (it == Golden(file).end()) throw std::runtime_error(file + " has no tensor '" + name + "'");
  return it->second.As<T>();
}

// max |a - b| / max(max |b|, floor): one number per tensor, relative to the tensor's scale.
double ScaledError(const float* a, const std::vector<float>& b, double floor = 1e-6) {
  double err = 0, scale = floor;
  for (size_t i = 0; i < b.size(); ++i) {
    err = std::max(err, std::abs(static_cast<double>(a[i]) - b[i]));
    scale = std::max(scale, std::abs(static_cast<double>(b[i])));
  }
  return err / scale;
}

struct GoldenRun {
  std::string f;
  nn::PolicyNetConfig cfg;
  nn::PolicyNet net{cfg};
  int64_t steps, batch, n;
  std::vector<uint8_t> obs = Get<uint8_t>(f, "obs"), starts = Get<uint8_t>(f, "episode_start");
  std::vector<float> av = Get(f, "action_vec"), h0 = Get(f, "h0"), c0 = Get(f, "c0");
  std::vector<int32_t> actions = Get<int32_t>(f, "actions");
  std::vector<float> old_logp = Get(f, "old_logp"), adv = Get(f, "advantages"), ret = Get(f, "returns");
  std::vector<double> hyper = Get<double>(f, "hyper");  // clip, vf, ent, max_norm, lr, adam_eps, steps
  PpoLossConfig loss_cfg;
  std::vector<float> dlogits, dvalues;

  explicit GoldenRun(const GoldenCase& c) : f(c.file), cfg(c.config()) {
    const auto shape = Get<int64_t>(f, "shape");
    steps = shape[0];
    batch = shape[1];
    n = steps * batch;
    const auto params = Get(f, "params");
    if (static_cast<int64_t>(params.size()) != net.num_params())
      throw std::runtime_error("golden parameter count differs from the reference network: regenerate it");
    std::copy(params.begin(), params.end(), net.params());
    loss_cfg = {hyper[0], hyper[1], hyper[2], true};
    dlogits.resize(n * cfg.n_actions);
    dvalues.resize(n);
  }
  // Evaluate, loss and backward (gradients zeroed first).
  PpoLossStats Step() {
    net.Evaluate({nn::PackedObs(obs.data(), av.data(), cfg.image_size, cfg.inputs), starts.data(), h0.data(), c0.data(),
                  steps, batch});
    const PpoLossStats s = PpoLoss<float>(loss_cfg, n, cfg.n_actions, net.logits(), net.values(), actions.data(),
                                          old_logp.data(), adv.data(), ret.data(), dlogits.data(), dvalues.data());
    net.ZeroGrad();
    net.Backward(dlogits.data(), dvalues.data());
    return s;
  }
};

TEST_P(GoldenTest, GoldenFileIsForThisNetwork) {
  const std::string f = GetParam().file;
  const auto config = Get<int64_t>(f, "config");
  EXPECT_EQ(config, testing::ConfigVector(GetParam().config()))
      << "tests/reference/reference_config.h changed: regenerate the golden file (docs/network.md)";
  // Our initialisation still produces the parameters the golden file was made from.
  nn::PolicyNet fresh(GetParam().config());
  const auto params = Get(f, "params");
  ASSERT_EQ(static_cast<int64_t>(params.size()), fresh.num_params());
  EXPECT_LT(ScaledError(fresh.params(), params), 1e-5)
      << "PolicyNet's initialisation changed: regenerate the golden file (docs/network.md)";
}

TEST_P(GoldenTest, ForwardMatchesPyTorch) {
  GoldenRun g(GetParam());
  g.Step();
  EXPECT_LT(ScaledError(g.net.logits(), Get(g.f, "logits")), 1e-5) << "logits";
  EXPECT_LT(ScaledError(g.net.values(), Get(g.f, "values")), 1e-5) << "values";
  EXPECT_LT(ScaledError(g.net.final_h(), Get(g.f, "final_h")), 1e-5) << "final h";
  EXPECT_LT(ScaledError(g.net.final_c(), Get(g.f, "final_c")), 1e-5) << "final c";
}

TEST_P(GoldenTest, LossAndEveryGradientMatchPyTorch) {
  GoldenRun g(GetParam());
  const PpoLossStats s = g.Step();
  const auto ref = Get<double>(g.f, "loss");  // loss, policy, value, entropy, approx_kl, clip_fraction
  const double ours[] = {s.loss, s.policy_loss, s.value_loss, s.entropy, s.approx_kl, s.clip_fraction};
  const char* names[] = {"loss", "policy_loss", "value_loss", "entropy", "approx_kl", "clip_fraction"};
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(ours[i], ref[i], 1e-5 * std::max(1.0, std::abs(ref[i]))) << names[i];
  EXPECT_GT(ref[5], 0.1) << "the golden minibatch should exercise clipping";

  const auto grads = Get(g.f, "grads");
  ASSERT_EQ(static_cast<int64_t>(grads.size()), g.net.num_params());
  for (const auto& t : g.net.layout().tensors()) {
    const std::vector<float> ref_t(grads.begin() + t.offset, grads.begin() + t.offset + t.size());
    const double err = ScaledError(g.net.grads() + t.offset, ref_t, 1e-9);
    EXPECT_LT(err, 2e-5) << "gradient of " << t.name << " differs from PyTorch (scaled error " << err << ")";
    EXPECT_TRUE(std::any_of(ref_t.begin(), ref_t.end(), [](float v) { return v != 0; }))
        << t.name << " has no gradient in the golden file: the comparison would be vacuous";
  }
  EXPECT_NEAR(GlobalNorm(g.net.grads(), g.net.num_params()), Get<double>(g.f, "grad_norm")[0], 1e-5);
}

TEST_P(GoldenTest, AdamStepsMatchPyTorch) {
  GoldenRun g(GetParam());
  const std::vector<float> start(g.net.params(), g.net.params() + g.net.num_params());
  Adam adam(g.net.num_params(), AdamConfig{0.9f, 0.999f, static_cast<float>(g.hyper[5])});
  const auto ref_losses = Get<double>(g.f, "adam_losses");
  ASSERT_EQ(ref_losses.size(), static_cast<size_t>(g.hyper[6]));
  for (size_t k = 0; k < ref_losses.size(); ++k) {
    const PpoLossStats s = g.Step();
    EXPECT_NEAR(s.loss, ref_losses[k], 1e-5 * std::max(1.0, std::abs(ref_losses[k]))) << "loss before step " << k;
    ClipGradNorm(g.net.grads(), g.net.num_params(), g.hyper[3]);
    adam.Step(g.net.params(), g.net.grads(), static_cast<float>(g.hyper[4]));
  }
  // Compare what the steps changed, tensor by tensor, on the scale of the learning rate.
  const auto after = Get(g.f, "params_after_adam");
  const double lr = g.hyper[4];
  for (const auto& t : g.net.layout().tensors()) {
    double err = 0;
    for (int64_t i = t.offset; i < t.offset + t.size(); ++i)
      err = std::max(err, std::abs((static_cast<double>(g.net.params()[i]) - start[i]) - (after[i] - start[i])));
    EXPECT_LT(err / lr, 2e-3) << "Adam update of " << t.name << " differs from PyTorch by " << err / lr << " lr";
  }
}

}  // namespace
}  // namespace qs
