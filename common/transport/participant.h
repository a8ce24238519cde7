// Participant: one process's membership in a DDS domain (RAII over dds_create_participant).
//
//   TransportConfig cfg;                       // domain_id, profile ("local" by default), peers
//   Participant participant(cfg, "qs-actor-3");
//   Writer<RolloutChunk> chunks(participant, kRolloutTopic, run_id, "actor-3", cfg);
//   ... another thread or a signal-handling thread: participant.RequestShutdown();
//
// The Cyclone configuration (CycloneConfig(cfg): a built-in profile, a file, inline XML or
// CYCLONEDDS_URI) is applied with dds_create_domain when this process first opens the domain;
// further participants on the same domain in the same process share it and must ask for the same
// configuration (ConfigError otherwise). The domain is deleted with its last Participant.
//
// Security: with an enabled SecurityConfig (keystore.h) the participant authenticates as that
// identity, with its permissions and the keystore's governance, through Cyclone's built-in
// plugins (set as participant QoS properties, so that each participant of a process can have an
// identity of its own, whatever the profile). The files are checked first (CheckKeystore: a bad
// one is a ConfigError naming it); if Cyclone still refuses, TransportError. Never a fallback to
// an unsecured participant.
//
// Shutdown: RequestShutdown() triggers a guard condition that every Reader / WaitGroup /
// WaitForReaders of this participant waits on, so a blocked wait returns kShutdown at once. It
// is sticky (every later wait returns at once too). It is thread-safe but not
// async-signal-safe: from a signal, wake a thread (e.g. sigwait) that calls it.
//
// Ownership: Writers, Readers and WaitGroups refer to their Participant, which must outlive
// them. Thread-safety: every member may be called from any thread.
#pragma once

#include <dds/dds.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>

#include "common/transport/keystore.h"
#include "common/transport/topics.h"
#include "proto/transport_config.pb.h"

namespace qs {

class Participant {
 public:
  // ConfigError for a bad config (ValidateTransport), a profile file that does not exist or a bad
  // keystore file; TransportError if Cyclone refuses the configuration or cannot create the
  // participant.
  explicit Participant(const TransportConfig& cfg, const std::string& name = "",
                       const SecurityConfig& security = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds_entity_t handle() const { return participant_; }
  uint32_t domain_id() const { return domain_id_; }
  bool secured() const { return secured_; }

  // The topic entity of a channel (type qs::Envelope), created on first use.
  dds_entity_t topic(Channel channel);

  // For a process whose work is done, before its endpoints are deleted: stops this process's
  // domain from taking in anything more (Cyclone's "deaf" mode; sending still works), then drops
  // what every reader of this participant holds. With Cyclone 0.10, a receive thread delivering
  // into a full KEEP_ALL reader (the chunk queue, once the learner stops taking) retries while it
  // holds back Cyclone's garbage collector, and any reader's dds_delete waits on that collector
  // for ever (docs/reliability.md). Affects every participant of the domain in this process.
  void StopReceiving() noexcept;

  void RequestShutdown();
  bool shutdown_requested() const { return shutdown_.load(std::memory_order_acquire); }
  // The guard condition RequestShutdown triggers (for attaching to a waitset).
  dds_entity_t shutdown_condition() const { return guard_; }

 private:
  void Release();  // deletes the participant and, if it was the last, the domain

  uint32_t domain_id_ = 0;
  bool secured_ = false;
  dds_entity_t participant_ = 0;
  dds_entity_t guard_ = 0;
  std::atomic<bool> shutdown_{false};
  std::mutex topics_mutex_;
  std::array<dds_entity_t, kNumChannels> topics_{};
};

}  // namespace qs
