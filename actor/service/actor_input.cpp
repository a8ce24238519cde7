#include "actor/service/actor_input.h"

#include <spdlog/spdlog.h>

#include <google/protobuf/util/message_differencer.h>

#include "actor/env/search_env.h"
#include "common/config/run_config.h"
#include "common/nn/network_config.h"
#include "common/nn/weights_io.h"

namespace qs {

std::string ActorInput::Problem(const Received<RunConfig>& r) const {
  if (r.source != kLearnerSource) return "not from the learner (source '" + r.source + "')";
  if (r.message.run_id() != run_id_) return "for run '" + r.message.run_id() + "'";
  try {  // what the actor builds from it: envs, network, batches
    ValidateRunConfig(r.message);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

std::optional<RunConfig> ActorInput::TakeRunConfig(Reader<RunConfig>& reader) {
  std::vector<Received<RunConfig>> got;
  reader.TakeAvailable(&got, 64);
  std::optional<RunConfig> newest;
  for (auto& r : got) {
    const std::string why = Problem(r);
    if (why.empty()) {
      newest = std::move(r.message);
    } else {
      ++run_config_rejected_;
      spdlog::warn("ignoring a run config: {}", why);
    }
  }
  return newest;
}

void ActorInput::DrainRunConfigs(Reader<RunConfig>& reader, const RunConfig& current) {
  std::vector<Received<RunConfig>> got;
  reader.TakeAvailable(&got, 64);
  for (const auto& r : got) {
    std::string why = Problem(r);
    if (why.empty() && !google::protobuf::util::MessageDifferencer::Equals(r.message, current))
      why = "differs from the config this actor joined with";
    if (why.empty()) continue;
    ++run_config_rejected_;
    spdlog::warn("ignoring a run config: {}", why);
  }
}

bool ActorInput::TakeWeights(Reader<PolicyWeights>& reader, nn::PolicyNet* net, uint64_t* version, bool* have) {
  std::vector<Received<PolicyWeights>> got;
  reader.TakeAvailable(&got, 64);
  bool changed = false;
  for (const auto& r : got) {
    // An old version from the learner is a repeat (transient-local history), not an attack.
    if (r.source == kLearnerSource && *have && r.message.version() <= *version) continue;
    try {
      if (r.source != kLearnerSource) throw std::runtime_error("not from the learner (source '" + r.source + "')");
      *version = nn::LoadWeightsProto(r.message, net);  // writes nothing unless every check passed
      *have = true;
      changed = true;
    } catch (const std::exception& e) {
      ++weights_rejected_;
      spdlog::warn("ignoring weights version {} from {}: {}", r.message.version(), r.source, e.what());
    }
  }
  return changed;
}

void ActorInput::Fill(const Reader<RunConfig>& run_reader, const Reader<PolicyWeights>& weights_reader,
                      ActorStatus* st) const {
  st->set_run_config_unparsable(run_reader.counters().malformed());
  st->set_run_config_rejected(run_config_rejected_);
  st->set_weights_unparsable(weights_reader.counters().malformed());
  st->set_weights_rejected(weights_rejected_);
}

}  // namespace qs
