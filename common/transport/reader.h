// Reader<Msg>: takes protobuf messages of one topic (topics.h) in one run's partition.
//
//   Reader<RolloutChunk> chunks(participant, kRolloutTopic, run_id, cfg);
//   std::vector<Received<RolloutChunk>> got;
//   switch (chunks.Take(&got, std::chrono::milliseconds(500))) {
//     case WaitResult::kData: ...; break;       // got has 1 .. max_messages new entries
//     case WaitResult::kTimeout: ...; break;    // nothing within the timeout
//     case WaitResult::kShutdown: return;       // Participant::RequestShutdown
//   }
//
// Bad input never throws (docs/design.md §3 "Bad input"): an empty payload or one that does not
// parse as Msg is dropped and counted (counters().empty / .unparsable); sequence gaps per source
// are counted as lost. Checks of content (run, layout, shapes, finite values) are the consumer's.
// Thread-safety: one thread takes; counters() may be read from any thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "common/transport/envelope_endpoint.h"
#include "common/transport/topics.h"

namespace qs {

template <typename Msg>
struct Received {
  std::string source;      // the writer's source id
  uint64_t sequence = 0;   // its envelope sequence number
  Msg message;
};

template <typename Msg>
class Reader {
 public:
  Reader(Participant& participant, const Topic<Msg>& topic, const std::string& run_id, const TransportConfig& cfg)
      : endpoint_(participant, topic.channel, run_id, cfg) {}

  // Appends up to max_messages messages to *out, waiting up to timeout for the first. kData if
  // it appended at least one; kShutdown once shutdown is requested (even if data is waiting);
  // kTimeout otherwise (malformed samples alone do not end the wait early).
  [[nodiscard]] WaitResult Take(std::vector<Received<Msg>>* out, std::chrono::nanoseconds timeout, size_t max_messages = 16) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (true) {
      if (endpoint_.participant().shutdown_requested()) return WaitResult::kShutdown;
      if (TakeAvailable(out, max_messages) > 0) return WaitResult::kData;
      const auto left = deadline - std::chrono::steady_clock::now();
      if (left <= std::chrono::nanoseconds::zero()) return WaitResult::kTimeout;
      const WaitResult r = endpoint_.Wait(left);
      if (r != WaitResult::kData) return r;
    }
  }

  // Takes what is there now, without waiting; returns how many messages it appended.
  size_t TakeAvailable(std::vector<Received<Msg>>* out, size_t max_messages = 16) {
    size_t appended = 0;
    endpoint_.TakeEach(max_messages, [&](const EnvelopeView& v) {
      Received<Msg>& r = out->emplace_back();
      if (!spare_.empty()) {  // parse into a used message: its buffers are already allocated
        r.message = std::move(spare_.back());
        spare_.pop_back();
      }
      if (v.size > static_cast<size_t>(INT32_MAX) || !r.message.ParseFromArray(v.data, static_cast<int>(v.size))) {
        out->pop_back();
        endpoint_.CountUnparsable();
        return;
      }
      r.source.assign(v.source);
      r.sequence = v.sequence;
      endpoint_.CountAccepted();
      ++appended;
    });
    return appended;
  }

  // Optional: hands the messages of *got back for reuse and clears it. With MB-sized messages
  // this saves allocating (and the kernel zeroing) fresh buffers for every one taken.
  void Recycle(std::vector<Received<Msg>>* got) {
    for (Received<Msg>& r : *got) {
      if (spare_.size() >= kMaxSpare) break;
      spare_.push_back(std::move(r.message));
    }
    got->clear();
  }

  ReaderCounters counters() const { return endpoint_.counters(); }
  int matched_writers() const { return endpoint_.matched_writers(); }
  int alive_writers() const { return endpoint_.alive_writers(); }
  uint64_t rejected() const { return endpoint_.rejected(); }
  [[nodiscard]] bool WaitForWriters(int n, std::chrono::milliseconds timeout) { return endpoint_.WaitForWriters(n, timeout); }
  EnvelopeReader& endpoint() { return endpoint_; }

 private:
  static constexpr size_t kMaxSpare = 32;
  EnvelopeReader endpoint_;
  std::vector<Msg> spare_;  // recycled messages, parsed into before new ones are made
};

}  // namespace qs
