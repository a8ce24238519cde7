// Writer<Msg>: publishes protobuf messages of one topic (topics.h) from one source.
//
//   Writer<RolloutChunk> chunks(participant, kRolloutTopic, run_id, "actor-3", cfg);
//   while (!chunks.Write(chunk)) {                 // false: queue full for write_timeout_ms
//     if (participant.shutdown_requested()) return;
//   }
//
// Each message is serialised into a buffer this writer reuses and carried as the payload of a
// qs::Envelope with the next sequence number (envelope_endpoint.h). Thread-safety: one thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/transport/envelope_endpoint.h"
#include "common/transport/topics.h"

namespace qs {

template <typename Msg>
class Writer {
 public:
  Writer(Participant& participant, const Topic<Msg>& topic, const std::string& run_id, std::string source,
         const TransportConfig& cfg)
      : endpoint_(participant, topic.channel, run_id, std::move(source), cfg) {}

  // True once written; false if the topic's queue stayed full for write_timeout_ms (nothing was
  // written: call again). A message that serialises to no bytes is a programming error (readers
  // count empty payloads as malformed): std::invalid_argument.
  [[nodiscard]] bool Write(const Msg& msg) {
    const size_t size = msg.ByteSizeLong();
    if (size == 0) throw std::invalid_argument("Writer<" + msg.GetTypeName() + ">::Write: empty message");
    if (buffer_.size() < size) buffer_.resize(size);
    msg.SerializeWithCachedSizesToArray(buffer_.data());
    return endpoint_.Write(buffer_.data(), size);
  }

  uint64_t last_sequence() const { return endpoint_.last_sequence(); }
  int matched_readers() const { return endpoint_.matched_readers(); }
  [[nodiscard]] bool WaitForReaders(int n, std::chrono::milliseconds timeout) { return endpoint_.WaitForReaders(n, timeout); }
  [[nodiscard]] bool WaitForAcks(std::chrono::milliseconds timeout) { return endpoint_.WaitForAcks(timeout); }
  EnvelopeWriter& endpoint() { return endpoint_; }

 private:
  EnvelopeWriter endpoint_;
  std::vector<uint8_t> buffer_;  // grows to the largest message, never shrinks
};

}  // namespace qs
