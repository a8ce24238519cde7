// The PPO loss: a case worked out by hand, and its gradient against finite differences.
#include "learner/ppo/ppo_loss.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/random.h"
#include "tests/common/nn/gradcheck.h"

namespace qs {
namespace {

TEST(PpoLossTest, TwoSamplesByHand) {
  // Row 0: p = (0.5, 0.5), action 0, old p 0.25 -> ratio 2 (clipped at 1.2).
  // Row 1: p = (0.75, 0.25), action 1, old p 0.25 -> ratio 1.
  const std::vector<double> logits = {0, 0, std::log(3.0), 0};
  const std::vector<double> values = {0.5, -1};
  const std::vector<int32_t> actions = {0, 1};
  const std::vector<float> old_logp = {std::log(0.25f), std::log(0.25f)};
  const std::vector<float> adv = {1, -1};  // normalised: ±1/√2 (unbiased std √2)
  const std::vector<float> ret = {1, 1};
  std::vector<double> dlogits(4), dvalues(2);
  const PpoLossConfig cfg;  // 0.2, 0.5, 0.01, normalised
  const PpoLossStats s = PpoLoss<double>(cfg, 2, 2, logits.data(), values.data(), actions.data(), old_logp.data(),
                                         adv.data(), ret.data(), dlogits.data(), dvalues.data());
  const double a = 1 / std::sqrt(2.0);
  const double policy = -(1.2 * a + (-a)) / 2;
  const double value = (0.25 + 4.0) / 2;
  const double entropy = (std::log(2.0) - (0.75 * std::log(0.75) + 0.25 * std::log(0.25))) / 2;
  EXPECT_NEAR(s.policy_loss, policy, 1e-6);
  EXPECT_NEAR(s.value_loss, value, 1e-6);
  EXPECT_NEAR(s.entropy, entropy, 1e-6);
  EXPECT_NEAR(s.loss, policy + 0.5 * value - 0.01 * entropy, 1e-6);
  EXPECT_NEAR(s.approx_kl, ((2 - 1) - std::log(2.0)) / 2, 1e-6);
  EXPECT_DOUBLE_EQ(s.clip_fraction, 0.5);
  // Value gradient: vf_coef · 2 (V - R) / N.
  EXPECT_NEAR(dvalues[0], 0.5 * 2 * (0.5 - 1) / 2, 1e-12);
  EXPECT_NEAR(dvalues[1], 0.5 * 2 * (-1 - 1) / 2, 1e-12);
  // Row 0 is clipped: only the entropy bonus moves its logits, towards the uniform it already is.
  EXPECT_NEAR(dlogits[0], 0.0, 1e-9);
  EXPECT_NEAR(dlogits[1], 0.0, 1e-9);
  // Row 1: -Â ρ / N · (onehot(1) - p) - ent_coef / N · ∂H/∂z.
  const double g = a * 1.0 / 2;  // -Â ρ / N with Â = -a
  const double h1 = -(0.75 * std::log(0.75) + 0.25 * std::log(0.25));
  const double dz0 = g * (0 - 0.75) - 0.01 / 2 * (-0.75 * (std::log(0.75) + h1));
  EXPECT_NEAR(dlogits[2], dz0, 1e-9);
  EXPECT_NEAR(dlogits[2] + dlogits[3], 0.0, 1e-12);  // softmax gradients sum to zero
}

TEST(PpoLossTest, GradientMatchesFiniteDifferences) {
  Rng rng(3);
  const int64_t n = 32, a = 6;
  auto logits = testing::RandomVector(n * a, rng, -2, 2);
  auto values = testing::RandomVector(n, rng, -1, 1);
  std::vector<int32_t> actions(n);
  std::vector<float> old_logp(n), adv(n), ret(n);
  for (int64_t i = 0; i < n; ++i) {
    actions[i] = static_cast<int32_t>(rng.Below(a));
    adv[i] = static_cast<float>(rng.Uniform(-2, 2));
    ret[i] = static_cast<float>(rng.Uniform(-1, 1));
  }
  {  // old log-probabilities near the current ones, some beyond the clip range
    std::vector<double> lp(n * a);
    double mx;
    for (int64_t i = 0; i < n; ++i) {
      mx = -1e9;
      for (int64_t j = 0; j < a; ++j) mx = std::max(mx, logits[i * a + j]);
      double z = 0;
      for (int64_t j = 0; j < a; ++j) z += std::exp(logits[i * a + j] - mx);
      old_logp[i] = static_cast<float>(logits[i * a + actions[i]] - mx - std::log(z) + rng.Uniform(-0.5, 0.5));
    }
  }
  const PpoLossConfig cfg;
  std::vector<double> dl(n * a), dv(n), scratch_l(n * a), scratch_v(n);
  PpoLossStats s = PpoLoss<double>(cfg, n, a, logits.data(), values.data(), actions.data(), old_logp.data(),
                                   adv.data(), ret.data(), dl.data(), dv.data());
  EXPECT_GT(s.clip_fraction, 0.1);  // both branches are exercised
  EXPECT_LT(s.clip_fraction, 0.9);
  auto loss = [&] {
    return PpoLoss<double>(cfg, n, a, logits.data(), values.data(), actions.data(), old_logp.data(), adv.data(),
                           ret.data(), scratch_l.data(), scratch_v.data())
        .loss;
  };
  EXPECT_TRUE(testing::GradientMatches(
      "dlogits", testing::CheckGradient(logits.data(), logits.size(), dl.data(), loss)));
  EXPECT_TRUE(testing::GradientMatches(
      "dvalues", testing::CheckGradient(values.data(), values.size(), dv.data(), loss)));
}

}  // namespace
}  // namespace qs
