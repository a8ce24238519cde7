#include "actor/eval/eval_policy.h"

#include <omp.h>

#include <filesystem>
#include <mutex>

#include "actor/baselines/greedy_policy.h"
#include "actor/baselines/random_policy.h"
#include "common/error.h"
#include "common/nn/categorical.h"
#include "common/nn/network_config.h"
#include "common/nn/policy_net.h"
#include "common/nn/weights_io.h"
#include "common/random.h"
#include "proto/config.pb.h"

namespace qs {
namespace {

class RandomEval final : public EvalPolicy {
 public:
  void Begin(const std::vector<SearchEnv*>&, const std::vector<uint64_t>& seeds) override {
    rngs_.clear();
    for (uint64_t s : seeds) rngs_.emplace_back(RandomPolicySeed(s));
  }
  void Act(const std::vector<SearchEnv*>& envs, std::vector<int>* actions) override {
    for (size_t k = 0; k < envs.size(); ++k) (*actions)[k] = rngs_[k].Act();
  }

 private:
  std::vector<RandomPolicy> rngs_;
};

class GreedyEval final : public EvalPolicy {
 public:
  void Begin(const std::vector<SearchEnv*>&, const std::vector<uint64_t>&) override {}
  void Act(const std::vector<SearchEnv*>& envs, std::vector<int>* actions) override {
    for (size_t k = 0; k < envs.size(); ++k) (*actions)[k] = GreedyAction(*envs[k]);
  }
};

template <typename P>
class SimpleFactory final : public PolicyFactory {
 public:
  explicit SimpleFactory(std::string name) : name_(std::move(name)) {}
  std::unique_ptr<EvalPolicy> Make() override { return std::make_unique<P>(); }
  int batch() const override { return 1; }
  const std::string& name() const override { return name_; }

 private:
  std::string name_;
};

// Networks are 15 MB each and slow to initialise: groups lease them from a pool, one per
// concurrently running group at most.
class NetworkFactory final : public PolicyFactory {
 public:
  NetworkFactory(const PolicySpec& spec, const RunConfig& cfg) : spec_(spec), net_cfg_(nn::FromProto(cfg.network())) {
    const std::string& path = spec.policy;
    if (!std::filesystem::is_regular_file(path)) throw ConfigError("--policy " + path + ": neither random, greedy nor an existing checkpoint file");
    const PolicyWeights msg = nn::LoadWeightsFile(path);
    auto net = std::make_unique<nn::PolicyNet>(net_cfg_);
    try {
      version_ = nn::LoadWeightsProto(msg, net.get());
    } catch (const nn::LayoutError& e) {
      throw ConfigError("policy checkpoint " + path + " does not fit the network of this run config (network.*): " +
                        e.what());
    }
    params_.assign(net->params(), net->params() + net->num_params());
    free_.push_back(std::move(net));
    name_ = spec.name.empty() ? std::filesystem::path(path).stem().string() : spec.name;
  }

  std::unique_ptr<EvalPolicy> Make() override;
  int batch() const override { return spec_.batch; }
  const std::string& name() const override { return name_; }

  std::unique_ptr<nn::PolicyNet> Lease() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!free_.empty()) {
        auto net = std::move(free_.back());
        free_.pop_back();
        return net;
      }
    }
    auto net = std::make_unique<nn::PolicyNet>(net_cfg_);
    std::copy(params_.begin(), params_.end(), net->params());
    return net;
  }
  void Return(std::unique_ptr<nn::PolicyNet> net) {
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(net));
  }
  const PolicySpec& spec() const { return spec_; }

 private:
  PolicySpec spec_;
  nn::PolicyNetConfig net_cfg_;
  std::vector<float> params_;
  uint64_t version_ = 0;
  std::string name_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<nn::PolicyNet>> free_;
};

class NetworkEval final : public EvalPolicy {
 public:
  explicit NetworkEval(NetworkFactory* f) : factory_(f), net_(f->Lease()) {}
  ~NetworkEval() override { factory_->Return(std::move(net_)); }

  // Each episode samples from a stream of its own, derived from its world seed: a sampled
  // episode is the same whatever the thread count, the batch, the other episodes of its group or
  // the order in which threads took the groups, so `--seed-base S --episodes 1` replays episode S.
  void Begin(const std::vector<SearchEnv*>& envs, const std::vector<uint64_t>& seeds) override {
    const int64_t k = static_cast<int64_t>(envs.size()), hidden = net_->config().state_size();
    h_.assign(k * hidden, 0.0f);
    c_.assign(k * hidden, 0.0f);
    start_.assign(k, 1);
    rngs_.clear();
    for (uint64_t seed : seeds) rngs_.emplace_back(DeriveSeed(factory_->spec().sample_seed, seed));
  }

  void Act(const std::vector<SearchEnv*>& envs, std::vector<int>* actions) override {
    // The evaluation's thread pool already uses every core: no OpenMP teams inside.
    omp_set_num_threads(1);
    const int64_t k = static_cast<int64_t>(envs.size()), s = net_->config().image_size;
    const ObservationInputs& inputs = net_->config().inputs;
    const int64_t frame = inputs.channels() * s * s, v = net_->config().action_vector_size;
    obs_.resize(k * frame);
    vec_.resize(k * v);
    for (int64_t i = 0; i < k; ++i) {
      const Observation& o = envs[i]->observation();
      if (o.size != s) throw ConfigError("observation size " + std::to_string(o.size) + " != network.image_size " + std::to_string(s));
      PackObservation(o, inputs, obs_.data() + i * frame, vec_.data() + i * v);
    }
    act_.resize(k);
    logp_.resize(k);
    value_.resize(k);
    const int64_t a = net_->config().n_actions;
    logits_.resize(k * a);
    logp_all_.resize(k * a);
    nn::PolicyNet::ActInput in;
    in.obs = nn::PackedObs(obs_.data(), vec_.data(), s, inputs);
    in.episode_start = start_.data();
    in.h = h_.data();
    in.c = c_.data();
    in.k = k;
    nn::PolicyNet::ActOutput out;
    out.h = h_.data();
    out.c = c_.data();
    out.action = act_.data();
    out.logp = logp_.data();
    out.value = value_.data();
    out.logits = logits_.data();
    net_->Act(in, out, nn::ActMode::kGreedy, nullptr);
    std::fill(start_.begin(), start_.end(), 0);
    if (!factory_->spec().sample) {
      for (int64_t i = 0; i < k; ++i) (*actions)[i] = act_[i];
      return;
    }
    // Sampled as Act samples (inverse CDF on the log-softmax), from each episode's stream.
    nn::LogSoftmax<float>(k, a, logits_.data(), logp_all_.data());
    for (int64_t i = 0; i < k; ++i) (*actions)[i] = nn::SampleCategorical<float>(logp_all_.data() + i * a, a, rngs_[i]);
  }

 private:
  NetworkFactory* factory_;
  std::unique_ptr<nn::PolicyNet> net_;
  std::vector<Rng> rngs_;  // one sampling stream per episode of the group
  std::vector<float> h_, c_, vec_, logp_, value_, logits_, logp_all_;
  std::vector<uint8_t> obs_, start_;
  std::vector<int32_t> act_;
};

std::unique_ptr<EvalPolicy> NetworkFactory::Make() { return std::make_unique<NetworkEval>(this); }

}  // namespace

std::unique_ptr<PolicyFactory> MakePolicyFactory(const PolicySpec& spec, const RunConfig& cfg) {
  if (spec.policy.empty()) throw ConfigError("--policy: give random, greedy or a checkpoint path");
  if (spec.policy == "random") return std::make_unique<SimpleFactory<RandomEval>>(spec.name.empty() ? "random" : spec.name);
  if (spec.policy == "greedy") return std::make_unique<SimpleFactory<GreedyEval>>(spec.name.empty() ? "greedy" : spec.name);
  if (spec.batch < 1 || spec.batch > 256) throw ConfigError("--batch " + std::to_string(spec.batch) + " is out of range: allowed 1 .. 256");
  return std::make_unique<NetworkFactory>(spec, cfg);
}

}  // namespace qs
