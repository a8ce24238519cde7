// The actor's checks of what it reads from the network: qs/run and qs/weights (docs/design.md §3
// "Bad input"). Anyone on the domain can publish in the run's partition, so a message is used
// only if it comes from the learner (source "learner"), is for this run, and fits: a run config
// must pass every range check (a huge network would otherwise be allocated), weights must match
// the network's layout and be finite. Everything refused is counted and reported in the actor's
// heartbeat (ActorStatus.*_unparsable / *_rejected); nothing stops the actor.
// Not thread-safe: the actor's loop owns it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "common/nn/policy_net.h"
#include "common/transport/reader.h"
#include "proto/config.pb.h"
#include "proto/status.pb.h"
#include "proto/weights.pb.h"

namespace qs {

// The source id the learner writes under (learner_service.cpp).
inline constexpr const char* kLearnerSource = "learner";

class ActorInput {
 public:
  explicit ActorInput(std::string run_id) : run_id_(std::move(run_id)) {}

  // Takes every run config available; returns the newest acceptable one, counting the others.
  std::optional<RunConfig> TakeRunConfig(Reader<RunConfig>& reader);
  // After joining: a config equal to `current` (a learner that resumed) is fine; any other is
  // counted and ignored (a run does not change its configuration).
  void DrainRunConfigs(Reader<RunConfig>& reader, const RunConfig& current);

  // Takes every weights message available and loads, in arrival order, each acceptable one newer
  // than *version into net; counts the unacceptable ones. True if the net changed.
  bool TakeWeights(Reader<PolicyWeights>& reader, nn::PolicyNet* net, uint64_t* version, bool* have);

  // Copies the counts, the readers' unparsable payloads included, into *st.
  void Fill(const Reader<RunConfig>& run_reader, const Reader<PolicyWeights>& weights_reader, ActorStatus* st) const;

 private:
  // Empty if cfg is acceptable, else why not.
  std::string Problem(const Received<RunConfig>& r) const;

  std::string run_id_;
  uint64_t run_config_rejected_ = 0, weights_rejected_ = 0;
};

}  // namespace qs
