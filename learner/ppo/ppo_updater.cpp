#include "learner/ppo/ppo_updater.h"

#include <chrono>
#include <cmath>

#include "learner/optim/grad_clip.h"
#include "common/config/ppo_config.h"
#include "learner/ppo/ppo_config.h"

namespace qs {
namespace {

bool AllFinite(const float* v, int64_t n) {
  bool ok = true;
#pragma omp parallel for simd reduction(&& : ok) schedule(static) if (n > (1 << 18))
  for (int64_t i = 0; i < n; ++i) ok = ok && std::isfinite(v[i]);
  return ok;
}

}  // namespace

double ExplainedVariance(const std::vector<float>& values, const std::vector<float>& returns) {
  const size_t n = returns.size();
  if (n < 2) return 0;
  double mr = 0, md = 0;
  for (size_t i = 0; i < n; ++i) {
    mr += returns[i];
    md += returns[i] - values[i];
  }
  mr /= n;
  md /= n;
  double vr = 0, vd = 0;
  for (size_t i = 0; i < n; ++i) {
    vr += (returns[i] - mr) * (returns[i] - mr);
    const double d = returns[i] - values[i] - md;
    vd += d * d;
  }
  return vr > 0 ? 1.0 - vd / vr : 0.0;
}

PpoUpdater::PpoUpdater(const PpoConfig& cfg, nn::PolicyNet* net)
    : cfg_(cfg),
      loss_cfg_(LossConfigFromProto(cfg)),
      schedule_(ScheduleFromProto(cfg)),
      net_(net),
      adam_(net->num_params(), AdamConfigFromProto(cfg)),
      rng_(DeriveSeed(cfg.seed(), 0x50504f /* "PPO" */)) {
  ValidatePpo(cfg);
}

UpdateStats PpoUpdater::Update(const RolloutBatch& batch) {
  const auto start = std::chrono::steady_clock::now();
  UpdateStats stats;
  const float lr = schedule_.At(env_steps_);
  stats.learning_rate = lr;
  env_steps_ += batch.samples();
  auto finish = [&](std::string reason) {
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    stats.samples_per_s = stats.seconds > 0 ? stats.samples / stats.seconds : 0;
    if (!reason.empty()) {
      stats.skipped = true;
      stats.skip_reason = std::move(reason);
    } else {
      ++version_;
    }
    stats.version = version_;
    stats.env_steps = env_steps_;
    // The statistics as the update leaves them: a skipped update has rolled its batch back out.
    if (cfg_.normalize_reward()) stats.return_stats = return_scale_.ToProto();
    return stats;
  };

  std::string err;  // why the batch cannot be trained on: the skip reason
  if (CheckRolloutBatch(batch, net_->config().n_actions, &err) != BatchProblem::kNone)
    return finish("malformed batch: " + err);
  if (batch.seq_len != cfg_.seq_len())
    return finish("malformed batch: batch seq_len " + std::to_string(batch.seq_len) + " differs from ppo.seq_len " +
                  std::to_string(cfg_.seq_len()));
  if (batch.hidden != net_->config().state_size() || batch.image_size != net_->config().image_size ||
      batch.action_vector_size != net_->config().action_vector_size ||
      batch.channels != net_->config().inputs.channels())
    return finish("malformed batch: batch shape (hidden " + std::to_string(batch.hidden) + ", image " +
                  std::to_string(batch.image_size) + ", channels " + std::to_string(batch.channels) +
                  ", action vector " + std::to_string(batch.action_vector_size) + ") does not fit the network");

  // Rollback point of the reward statistics too: a skipped update leaves no trace.
  const ReturnScale saved_scale = return_scale_;
  if (cfg_.normalize_reward()) return_scale_.Observe(batch, cfg_.gamma());
  stats.reward_scale = cfg_.normalize_reward() ? return_scale_.scale() : 1.0;
  const Advantages adv = ComputeGae(batch, cfg_.gamma(), cfg_.gae_lambda(), stats.reward_scale);
  stats.explained_variance = ExplainedVariance(batch.values, adv.returns);

  // Rollback point.
  const int64_t P = net_->num_params();
  saved_params_.assign(net_->params(), net_->params() + P);
  saved_m_ = adam_.m();
  saved_v_ = adam_.v();
  const int64_t saved_step = adam_.step();

  err = RunEpochs(batch, adv, lr, &stats);
  if (!err.empty()) {
    std::copy(saved_params_.begin(), saved_params_.end(), net_->params());
    adam_.m() = saved_m_;
    adam_.v() = saved_v_;
    adam_.set_step(saved_step);
    return_scale_ = saved_scale;
  }
  return finish(err);
}

std::string PpoUpdater::RunEpochs(const RolloutBatch& batch, const Advantages& adv, float lr, UpdateStats* stats) {
  nn::PolicyNet& net = *net_;
  const int64_t P = net.num_params(), A = net.config().n_actions;
  const int64_t per_mb = std::max<int64_t>(1, cfg_.minibatch_size() / batch.seq_len);
  double sums[7] = {0, 0, 0, 0, 0, 0, 0};
  auto average = [&] {
    const double k = stats->minibatches ? 1.0 / stats->minibatches : 0.0;
    stats->loss = sums[0] * k;
    stats->policy_loss = sums[1] * k;
    stats->value_loss = sums[2] * k;
    stats->entropy = sums[3] * k;
    stats->approx_kl = sums[4] * k;
    stats->clip_fraction = sums[5] * k;
    stats->grad_norm = sums[6] * k;
  };
  for (int epoch = 0; epoch < cfg_.n_epochs(); ++epoch) {
    const auto groups = ShuffleSequences(batch.num_sequences(), per_mb, rng_);
    for (size_t g = 0; g < groups.size(); ++g) {
      const std::string where = "epoch " + std::to_string(epoch) + " minibatch " + std::to_string(g);
      GatherMinibatch(batch, adv, groups[g], &mb_);
      const int64_t n = mb_.samples();
      net.Evaluate({nn::PackedObs(mb_.obs.data(), mb_.action_vec.data(), batch.image_size, net.config().inputs),
                    mb_.episode_start.data(), mb_.h0.data(), mb_.c0.data(), mb_.steps, mb_.batch});
      dlogits_.resize(static_cast<size_t>(n * A));
      dvalues_.resize(static_cast<size_t>(n));
      const PpoLossStats ls = PpoLoss<float>(loss_cfg_, n, A, net.logits(), net.values(), mb_.actions.data(),
                                             mb_.old_logp.data(), mb_.advantages.data(), mb_.returns.data(),
                                             dlogits_.data(), dvalues_.data());
      if (!std::isfinite(ls.loss) || !std::isfinite(ls.approx_kl)) {
        average();
        return "non-finite loss in " + where;
      }
      net.ZeroGrad();
      net.Backward(dlogits_.data(), dvalues_.data());
      const double norm = ClipGradNorm(net.grads(), P, cfg_.max_grad_norm());
      if (!std::isfinite(norm)) {
        average();
        return "non-finite gradient norm in " + where;
      }
      adam_.Step(net.params(), net.grads(), lr);
      if (!AllFinite(net.params(), P)) {
        average();
        return "non-finite parameters after the Adam step in " + where;
      }
      const double vals[7] = {ls.loss, ls.policy_loss, ls.value_loss, ls.entropy, ls.approx_kl, ls.clip_fraction, norm};
      for (int i = 0; i < 7; ++i) sums[i] += vals[i];
      ++stats->minibatches;
      stats->samples += n;
    }
  }
  average();
  return "";
}

}  // namespace qs
