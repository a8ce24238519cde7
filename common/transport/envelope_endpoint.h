// Untyped endpoints over the qs::Envelope topic type: what Writer<Msg> / Reader<Msg> (writer.h,
// reader.h) are built on, and what tools use to move raw payload bytes (the rollout store's
// replay, tests that inject malformed payloads).
//
// Both create their own publisher / subscriber in the partition run_id (ValidateRunId), with the
// channel's QoS (qos.h). Every dds_* return code is checked: TransportError names the call.
//
// Thread-safety: one thread uses an endpoint at a time; counters() and the matched / alive
// counts may be read from any thread. Ownership: the Participant must outlive the endpoint.
#pragma once

#include <dds/dds.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>

#include "common/transport/envelope_cdr.h"  // EnvelopeView
#include "common/transport/participant.h"
#include "common/transport/topics.h"
#include "proto/transport_config.pb.h"

namespace qs {

enum class WaitResult { kData, kTimeout, kShutdown };

class EnvelopeWriter {
 public:
  // source: this writer's key ("learner", "actor-3"): one DDS instance per source.
  EnvelopeWriter(Participant& participant, Channel channel, const std::string& run_id, std::string source,
                 const TransportConfig& cfg);
  ~EnvelopeWriter();
  EnvelopeWriter(const EnvelopeWriter&) = delete;
  EnvelopeWriter& operator=(const EnvelopeWriter&) = delete;

  // Publishes payload[0, size) with the next sequence number. Blocks while the topic's queue is
  // full (reliable keep-all back-pressure) for at most TransportConfig.write_timeout_ms; returns
  // false if it timed out (nothing was written and the sequence number is not used: try again),
  // true once Cyclone has the sample. The bytes are copied before it returns.
  [[nodiscard]] bool Write(const uint8_t* payload, size_t size);

  const std::string& source() const { return source_; }
  uint64_t last_sequence() const { return sequence_; }  // 0 before the first write
  int matched_readers() const;

  // Waits until at least n readers match (volatile topics lose what is written before), the
  // timeout passes (false) or shutdown is requested (false).
  [[nodiscard]] bool WaitForReaders(int n, std::chrono::milliseconds timeout);

  // Waits until every matched reader has acknowledged everything written (true) or the timeout
  // passes (false). Call before deleting a writer whose last samples must arrive.
  [[nodiscard]] bool WaitForAcks(std::chrono::milliseconds timeout);

  dds_entity_t handle() const { return writer_; }

 private:
  Participant* participant_;
  std::string source_;
  std::string topic_name_;
  dds_entity_t publisher_ = 0;
  dds_entity_t writer_ = 0;
  dds_entity_t match_waitset_ = 0;
  uint64_t sequence_ = 0;
};

// What a reader has seen, since it was created. Malformed payloads are counted, never thrown.
struct ReaderCounters {
  uint64_t received = 0;    // envelopes with data taken, malformed ones included
  uint64_t accepted = 0;    // handed to the caller
  uint64_t empty = 0;       // payload of zero bytes
  uint64_t unparsable = 0;  // payload that does not parse as the topic's message (typed Reader)
  uint64_t lost = 0;        // sequence numbers skipped by a source (a restarted source is no loss)
  uint64_t deserialised = 0;  // envelopes read through a full deserialisation, not in place
  uint64_t malformed() const { return empty + unparsable; }
};

class EnvelopeReader {
 public:
  EnvelopeReader(Participant& participant, Channel channel, const std::string& run_id, const TransportConfig& cfg);
  ~EnvelopeReader();
  EnvelopeReader(const EnvelopeReader&) = delete;
  EnvelopeReader& operator=(const EnvelopeReader&) = delete;

  // Waits until a sample is available, the timeout passes or shutdown is requested (which wins
  // over data). On a waitset: no polling.
  [[nodiscard]] WaitResult Wait(std::chrono::nanoseconds timeout);

  // Takes up to max_samples available samples without waiting and calls fn for each one with
  // data and a non-empty payload (empty ones are counted and skipped). Returns how many it
  // passed to fn.
  size_t TakeEach(size_t max_samples, const std::function<void(const EnvelopeView&)>& fn);

  // For the typed Reader: a payload that fn could not use.
  void CountUnparsable() { unparsable_.fetch_add(1, std::memory_order_relaxed); }
  void CountAccepted() { accepted_.fetch_add(1, std::memory_order_relaxed); }

  ReaderCounters counters() const;
  int matched_writers() const;
  // Samples the cache refused because it was full (resource limits): each is retransmitted by
  // its writer later, so this counts back-pressure events, not loss.
  uint64_t rejected() const;
  // Writers whose liveliness lease is current (on qs/status: processes alive).
  int alive_writers() const;

  // Waits until at least n writers match, the timeout passes (false) or shutdown (false).
  [[nodiscard]] bool WaitForWriters(int n, std::chrono::milliseconds timeout);

  dds_entity_t handle() const { return reader_; }
  dds_entity_t read_condition() const { return read_condition_; }
  Participant& participant() const { return *participant_; }

 private:
  // Counts a received envelope (sequence gaps, empty payloads) and passes it to fn.
  void Deliver(const EnvelopeView& view, const std::function<void(const EnvelopeView&)>& fn, size_t* passed);

  Participant* participant_;
  std::string topic_name_;
  dds_entity_t subscriber_ = 0;
  dds_entity_t reader_ = 0;
  dds_entity_t read_condition_ = 0;
  dds_entity_t waitset_ = 0;
  dds_entity_t match_waitset_ = 0;
  std::map<std::string, uint64_t, std::less<>> last_sequence_;  // per source
  std::atomic<uint64_t> received_{0}, accepted_{0}, empty_{0}, unparsable_{0}, lost_{0}, deserialised_{0};
};

// Waits on several readers at once (e.g. the learner on rollouts and heartbeats) and on the
// participant's shutdown. The readers must outlive the group; one thread uses it.
class WaitGroup {
 public:
  explicit WaitGroup(Participant& participant);
  ~WaitGroup();
  WaitGroup(const WaitGroup&) = delete;
  WaitGroup& operator=(const WaitGroup&) = delete;

  void Add(const EnvelopeReader& reader);
  // kData when any of the readers has a sample.
  WaitResult Wait(std::chrono::nanoseconds timeout);

 private:
  Participant* participant_;
  dds_entity_t waitset_ = 0;
};

}  // namespace qs
