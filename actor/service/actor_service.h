// The actor service (qs-actor): joins a run by id and streams trajectories to its learner.
//
//   1. waits (on DDS waitsets, no busy loop) for the run's RunConfig on qs/run (transient-local:
//      the learner's latest config arrives at once) and for the latest PolicyWeights on
//      qs/weights;
//   2. runs K envs (BatchedEnv) with batched PolicyNet::Act (RolloutCollector), the world
//      seeds of env k, episode j being train_base + actor_id * 2^32 + k + j K, so no two actors
//      (and no actor and an evaluation) ever play the same world;
//   3. every L = ppo.seq_len steps publishes one RolloutChunk per env on qs/rollout (reliable,
//      keep-all: when the learner's queue is full the write blocks — back-pressure, never loss),
//      the EpisodeSummary of every finished episode on qs/episode, and an ActorStatus heartbeat
//      on qs/status every transport.heartbeat_period_s;
//   4. between chunks takes the newest weights that arrived. Run configs and weights that are
//      not the learner's, not this run's or do not fit are logged, counted in the heartbeat and
//      ignored (actor_input.h).
// Run() returns when the participant's shutdown is requested (SIGINT/SIGTERM in qs-actor).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "common/config/config_fwd.h"
#include "common/transport/participant.h"

namespace qs {

struct ActorOptions {
  std::string run_id;
  uint32_t actor_id = 0;
  int envs = 4;     // K
  int threads = 1;  // env-stepping threads, the caller included
};

class ActorService {
 public:
  ActorService(const ActorOptions& options, const TransportConfig& transport, Participant* participant);
  ~ActorService();
  // Returns once shutdown is requested, its last chunks acknowledged (or 2 s passed). The DDS
  // endpoints live until the service is destroyed, so that the caller can bound their teardown
  // first (qs-actor arms ExitAfter, then destroys the service).
  void Run();

  uint64_t chunks_sent() const { return chunks_sent_; }

 private:
  struct Loop;
  std::unique_ptr<Loop> loop_;  // what Run() built (declared first: destroyed after the rest)
  ActorOptions opt_;
  TransportConfig transport_;
  Participant* participant_;
  uint64_t chunks_sent_ = 0;
};

// First world seed of actor actor_id: disjoint 2^32-wide ranges above seeds.train_base.
uint64_t ActorSeedBase(const SeedConfig& seeds, uint32_t actor_id);

}  // namespace qs
