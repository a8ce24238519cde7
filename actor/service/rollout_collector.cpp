#include "actor/service/rollout_collector.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace qs {

RolloutCollector::RolloutCollector(BatchedEnv* envs, nn::PolicyNet* net, uint64_t seed)
    : envs_(envs), net_(net), rng_(seed) {
  k_ = envs->size();
  h_size_ = static_cast<int>(net->config().state_size());
  s_ = static_cast<int>(net->config().image_size);
  v_ = static_cast<int>(net->config().action_vector_size);
  if (v_ != kActionVectorSize) throw std::invalid_argument("network action_vector_size does not match the env's 9");
  obs_ = envs->Reset();
  if (obs_.empty() || obs_[0]->size != s_) {
    throw std::invalid_argument("network image_size does not match the env's observation size");
  }
  start_.assign(k_, 1);
  h_.assign(static_cast<size_t>(k_) * h_size_, 0.0f);
  c_.assign(h_.size(), 0.0f);
  running_.assign(k_, Running{});
  for (int e = 0; e < k_; ++e) running_[e].poses.push_back(envs->env(e).pose());
  av_.resize(static_cast<size_t>(k_) * v_);
  actions_.resize(k_);
  logp_.resize(k_);
  value_.resize(k_);
}

void RolloutCollector::Values(const std::vector<const Observation*>& obs, const std::vector<int>& envs,
                              const std::vector<uint8_t>& starts, float* out) {
  const int n = static_cast<int>(envs.size());
  if (n == 0) return;
  const ObservationInputs& inputs = net_->config().inputs;
  const size_t frame = static_cast<size_t>(inputs.channels()) * s_ * s_;
  packed_.resize(n * frame);
  packed_av_.resize(static_cast<size_t>(n) * v_);
  vh_.resize(static_cast<size_t>(n) * h_size_);
  vc_.resize(vh_.size());
  vaction_.resize(n);
  vlogp_.resize(n);
  vvalue_.resize(n);
  for (int i = 0; i < n; ++i) {
    PackObservation(*obs[i], inputs, packed_.data() + i * frame, packed_av_.data() + i * v_);
    std::copy_n(h_.begin() + envs[i] * h_size_, h_size_, vh_.begin() + i * h_size_);
    std::copy_n(c_.begin() + envs[i] * h_size_, h_size_, vc_.begin() + i * h_size_);
  }
  nn::PolicyNet::ActInput in;
  in.obs = nn::PackedObs(packed_.data(), packed_av_.data(), s_, inputs);
  in.episode_start = starts.data();
  in.h = vh_.data();
  in.c = vc_.data();
  in.k = n;
  nn::PolicyNet::ActOutput act;
  act.h = vh_.data();  // scratch copies: the real states do not advance
  act.c = vc_.data();
  act.action = vaction_.data();
  act.logp = vlogp_.data();
  act.value = vvalue_.data();
  net_->Act(in, act, nn::ActMode::kGreedy, nullptr);
  std::copy_n(vvalue_.begin(), n, out);
}

// Records the observation each env acts on at step t, then acts on the batch's own copy of it.
void RolloutCollector::Act(RolloutBatch* batch, int64_t t) {
  const ObservationInputs& inputs = net_->config().inputs;
  for (int e = 0; e < k_; ++e) {
    PackObservation(*obs_[e], inputs, batch->obs_at(e, t), batch->action_vec_at(e, t));
    batch->episode_start[batch->row(e, t)] = start_[e];
    batch->RecordState(e, t, h_.data() + e * h_size_, c_.data() + e * h_size_);
    std::copy_n(batch->action_vec_at(e, t), v_, av_.begin() + e * v_);
  }
  nn::PolicyNet::ActInput in;
  // The batch's own copy of the images: env e's row (e, t) is `steps` rows after env e-1's.
  in.obs = nn::PackedObs(batch->obs_at(0, t), av_.data(), s_, inputs);
  in.obs.image_stride = batch->steps * batch->obs_size();
  in.episode_start = start_.data();
  in.h = h_.data();
  in.c = c_.data();
  in.k = k_;
  nn::PolicyNet::ActOutput out;
  out.h = h_.data();
  out.c = c_.data();
  out.action = actions_.data();
  out.logp = logp_.data();
  out.value = value_.data();
  net_->Act(in, out, nn::ActMode::kSample, &rng_);
}

// Env e's result of step t into the batch and its running episode; a finished episode is reported.
// Returns true if the episode hit the time limit (its final observation needs a value).
bool RolloutCollector::Record(const StepResult& res, int e, int64_t t, RolloutBatch* batch,
                              std::vector<FinishedEpisode>* finished) {
  const int64_t r = batch->row(e, t);
  batch->actions[r] = actions_[e];
  batch->logp[r] = logp_[e];
  batch->values[r] = value_[e];
  batch->rewards[r] = res.reward;
  batch->terminated[r] = res.terminated;
  batch->truncated[r] = res.truncated;
  batch->truncation_value[r] = 0.0f;
  Running& run = running_[e];
  run.ret += res.reward;
  run.invalid += res.info.invalid;
  ++run.steps;
  if (res.info.success && run.success_step < 0) run.success_step = run.steps;
  run.poses.push_back(res.info.pose);
  start_[e] = 0;
  obs_[e] = res.observation;
  if (!res.terminated && !res.truncated) return false;
  FinishedEpisode rec;
  rec.env = e;
  rec.seed = envs_->current_seed(e) - static_cast<uint64_t>(k_);  // the seed of the episode that ended
  rec.steps = run.steps;
  rec.episode_return = run.ret;
  rec.success = res.info.success;
  rec.success_step = run.success_step;
  rec.final_entropy = res.info.mean_entropy;
  rec.invalid_actions = run.invalid;
  rec.poses = std::move(run.poses);
  finished->push_back(std::move(rec));
  run = Running{};
  run.poses.push_back(envs_->env(e).pose());  // the new episode's start
  start_[e] = 1;
  return res.truncated;
}

void RolloutCollector::Collect(RolloutBatch* batch, std::vector<FinishedEpisode>* finished) {
  if (batch->envs != k_ || batch->hidden != h_size_ || batch->image_size != s_ || batch->action_vector_size != v_ ||
      batch->channels != net_->config().inputs.channels()) {
    throw std::invalid_argument("RolloutCollector::Collect: batch shape does not match the envs and the network");
  }
  std::vector<int> ended_truncated;
  std::vector<const Observation*> final_obs;
  std::vector<uint8_t> no_starts;
  std::vector<float> tvalues;
  for (int64_t t = 0; t < batch->steps; ++t) {
    Act(batch, t);
    const std::vector<int> actions(actions_.begin(), actions_.end());
    const std::vector<StepResult>& results = envs_->Step(actions);
    ended_truncated.clear();
    final_obs.clear();
    for (int e = 0; e < k_; ++e) {
      if (Record(results[e], e, t, batch, finished)) {
        ended_truncated.push_back(e);
        final_obs.push_back(&envs_->final_observation(e));
      }
    }
    if (!ended_truncated.empty()) {
      // V(final observation) with the state after this step: bootstraps the time-limit cut.
      no_starts.assign(ended_truncated.size(), 0);
      tvalues.resize(ended_truncated.size());
      Values(final_obs, ended_truncated, no_starts, tvalues.data());
      for (size_t i = 0; i < ended_truncated.size(); ++i) {
        batch->truncation_value[batch->row(ended_truncated[i], t)] = tvalues[i];
      }
    }
  }
  // Bootstrap value after the last step (ignored by the learner where that step ended an episode).
  std::vector<int> all(k_);
  for (int e = 0; e < k_; ++e) all[e] = e;
  Values(obs_, all, start_, batch->bootstrap_value.data());
}

}  // namespace qs
