#include "common/transport/envelope_endpoint.h"

#include <algorithm>
#include <limits>

#include "common/config/text_config.h"
#include "common/transport/dds_check.h"
#include "common/transport/qos.h"
#include "common/transport/transport_config.h"
#include "proto/envelope.h"

#include <dds/ddsi/ddsi_serdata.h>

namespace qs {
namespace {

using Clock = std::chrono::steady_clock;

// A relative DDS timeout; anything beyond a day waits forever, negative is "don't wait".
dds_duration_t ToDdsDuration(std::chrono::nanoseconds timeout) {
  if (timeout <= std::chrono::nanoseconds::zero()) return 0;
  if (timeout > std::chrono::hours(24)) return DDS_INFINITY;
  return static_cast<dds_duration_t>(timeout.count());
}

// A waitset with the participant's shutdown guard attached (attach argument 0).
dds_entity_t NewWaitset(Participant& participant) {
  const dds_entity_t ws = DdsCheck(dds_create_waitset(participant.handle()), "dds_create_waitset");
  const dds_return_t rc = dds_waitset_attach(ws, participant.shutdown_condition(), 0);
  if (rc < 0) {
    dds_delete(ws);
    DdsCheck(rc, "dds_waitset_attach(shutdown guard)");
  }
  return ws;
}

void Attach(dds_entity_t waitset, dds_entity_t entity, dds_attach_t arg, const char* what) {
  DdsCheck(dds_waitset_attach(waitset, entity, arg), std::string("dds_waitset_attach(") + what + ")");
}

// Waits on waitset until it triggers or the timeout passes; the caller re-checks its condition.
void WaitOnce(dds_entity_t waitset, std::chrono::nanoseconds timeout, const std::string& what) {
  dds_attach_t triggered[4];
  DdsCheck(dds_waitset_wait(waitset, triggered, 4, ToDdsDuration(timeout)), "dds_waitset_wait(" + what + ")");
}

// Loop of "check, else wait for a status change" with a deadline (no polling: reading the status
// resets its trigger, so the waitset blocks until the next change).
template <typename Ready>
bool WaitUntil(Participant& participant, dds_entity_t waitset, std::chrono::milliseconds timeout,
               const std::string& what, Ready ready) {
  const auto deadline = Clock::now() + timeout;
  while (true) {
    if (participant.shutdown_requested()) return false;
    if (ready()) return true;
    const auto left = deadline - Clock::now();
    if (left <= Clock::duration::zero()) return false;
    WaitOnce(waitset, left, what);
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// EnvelopeWriter

EnvelopeWriter::EnvelopeWriter(Participant& participant, Channel channel, const std::string& run_id,
                               std::string source, const TransportConfig& cfg)
    : participant_(&participant), source_(std::move(source)), topic_name_(TopicName(channel)) {
  ValidateRunId(run_id);
  Require(!source_.empty(), "source", "\"\"", "a writer needs a source id");
  const dds_entity_t topic = participant.topic(channel);
  Qos partition = PartitionQos(run_id);
  publisher_ = DdsCheck(dds_create_publisher(participant.handle(), partition.get(), nullptr), "dds_create_publisher");
  try {
    Qos qos = ChannelQos(channel, cfg);
    writer_ = DdsCheck(dds_create_writer(publisher_, topic, qos.get(), nullptr), "dds_create_writer(" + topic_name_ + ")");
  } catch (...) {
    dds_delete(publisher_);
    throw;
  }
}

EnvelopeWriter::~EnvelopeWriter() {
  if (match_waitset_ > 0) DdsCheckNoThrow(dds_delete(match_waitset_), "dds_delete(waitset)");
  // Deletes the writer too. A reliable writer's unacknowledged samples are dropped with it:
  // callers that must deliver everything wait for acknowledgements first (dds_wait_for_acks).
  DdsCheckNoThrow(dds_delete(publisher_), "dds_delete(publisher " + topic_name_ + ")");
}

bool EnvelopeWriter::Write(const uint8_t* payload, size_t size) {
  if (size > std::numeric_limits<uint32_t>::max()) {
    throw TransportError("dds_write(" + topic_name_ + "): payload of " + std::to_string(size) + " bytes is too large");
  }
  qs_Envelope envelope{};
  envelope.source = const_cast<char*>(source_.c_str());  // Cyclone only reads the sample
  envelope.sequence_number = sequence_ + 1;
  envelope.payload._buffer = const_cast<uint8_t*>(payload);
  envelope.payload._length = envelope.payload._maximum = static_cast<uint32_t>(size);
  envelope.payload._release = false;  // the buffer is ours
  const dds_return_t rc = dds_write(writer_, &envelope);
  if (rc == DDS_RETCODE_TIMEOUT) return false;
  DdsCheck(rc, "dds_write(" + topic_name_ + ")");
  ++sequence_;
  return true;
}

int EnvelopeWriter::matched_readers() const {
  dds_publication_matched_status_t status;
  DdsCheck(dds_get_publication_matched_status(writer_, &status), "dds_get_publication_matched_status");
  return static_cast<int>(status.current_count);
}

bool EnvelopeWriter::WaitForReaders(int n, std::chrono::milliseconds timeout) {
  if (match_waitset_ <= 0) {
    DdsCheck(dds_set_status_mask(writer_, DDS_PUBLICATION_MATCHED_STATUS), "dds_set_status_mask");
    match_waitset_ = NewWaitset(*participant_);
    Attach(match_waitset_, writer_, 1, "writer");
  }
  return WaitUntil(*participant_, match_waitset_, timeout, topic_name_, [&] { return matched_readers() >= n; });
}

bool EnvelopeWriter::WaitForAcks(std::chrono::milliseconds timeout) {
  const dds_return_t rc = dds_wait_for_acks(writer_, ToDdsDuration(timeout));
  if (rc == DDS_RETCODE_TIMEOUT) return false;
  DdsCheck(rc, "dds_wait_for_acks(" + topic_name_ + ")");
  return true;
}

// ---------------------------------------------------------------------------------------------
// EnvelopeReader

EnvelopeReader::EnvelopeReader(Participant& participant, Channel channel, const std::string& run_id,
                               const TransportConfig& cfg)
    : participant_(&participant), topic_name_(TopicName(channel)) {
  ValidateRunId(run_id);
  const dds_entity_t topic = participant.topic(channel);
  Qos partition = PartitionQos(run_id);
  subscriber_ =
      DdsCheck(dds_create_subscriber(participant.handle(), partition.get(), nullptr), "dds_create_subscriber");
  try {
    Qos qos = ChannelQos(channel, cfg);
    reader_ = DdsCheck(dds_create_reader(subscriber_, topic, qos.get(), nullptr), "dds_create_reader(" + topic_name_ + ")");
    read_condition_ = DdsCheck(dds_create_readcondition(reader_, DDS_ANY_STATE), "dds_create_readcondition");
    waitset_ = NewWaitset(participant);
    Attach(waitset_, read_condition_, 1, "read condition");
  } catch (...) {
    if (waitset_ > 0) dds_delete(waitset_);
    dds_delete(subscriber_);
    throw;
  }
}

EnvelopeReader::~EnvelopeReader() {
  if (match_waitset_ > 0) DdsCheckNoThrow(dds_delete(match_waitset_), "dds_delete(waitset)");
  DdsCheckNoThrow(dds_delete(waitset_), "dds_delete(waitset)");
  DdsCheckNoThrow(dds_delete(subscriber_), "dds_delete(subscriber " + topic_name_ + ")");
}

WaitResult EnvelopeReader::Wait(std::chrono::nanoseconds timeout) {
  if (participant_->shutdown_requested()) return WaitResult::kShutdown;
  dds_attach_t triggered[2];
  const dds_return_t n =
      DdsCheck(dds_waitset_wait(waitset_, triggered, 2, ToDdsDuration(timeout)), "dds_waitset_wait(" + topic_name_ + ")");
  if (participant_->shutdown_requested()) return WaitResult::kShutdown;
  return n > 0 ? WaitResult::kData : WaitResult::kTimeout;
}

namespace {

// A received envelope straight from Cyclone's serialised sample (dds_takecdr), so that the
// payload is read where it lies instead of being copied into a deserialised qs_Envelope first:
// one copy of every chunk fewer on the learner (ParseEnvelopeCdr, envelope_cdr.h).
class SerializedEnvelope {
 public:
  explicit SerializedEnvelope(ddsi_serdata* sd) : sd_(sd) {
    const uint32_t size = ddsi_serdata_size(sd);
    ref_sd_ = ddsi_serdata_to_ser_ref(sd, 0, size, &ref_);
    if (!ref_sd_ || ref_.iov_len != size) return;  // not contiguous: use the slow path
    ok_ = ParseEnvelopeCdr(static_cast<const uint8_t*>(ref_.iov_base), size, &view_);
  }
  ~SerializedEnvelope() {
    if (ref_sd_) ddsi_serdata_to_ser_unref(ref_sd_, &ref_);
  }
  SerializedEnvelope(const SerializedEnvelope&) = delete;
  SerializedEnvelope& operator=(const SerializedEnvelope&) = delete;

  bool ok() const { return ok_; }
  const EnvelopeView& view() const { return view_; }

 private:
  ddsi_serdata* sd_;
  ddsi_serdata* ref_sd_ = nullptr;
  ddsrt_iovec_t ref_{};
  bool ok_ = false;
  EnvelopeView view_;
};

}  // namespace

size_t EnvelopeReader::TakeEach(size_t max_samples, const std::function<void(const EnvelopeView&)>& fn) {
  constexpr size_t kBatch = 16;
  size_t passed = 0;
  while (max_samples > 0) {
    const size_t want = std::min(kBatch, max_samples);
    ddsi_serdata* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    const dds_return_t n = DdsCheck(dds_takecdr(reader_, samples, static_cast<uint32_t>(want), infos, DDS_ANY_STATE),
                                    "dds_takecdr(" + topic_name_ + ")");
    if (n == 0) break;
    // The references go back even if fn throws.
    struct Refs {
      ddsi_serdata** samples;
      int32_t n;
      ~Refs() {
        for (int32_t i = 0; i < n; ++i) ddsi_serdata_unref(samples[i]);
      }
    } refs{samples, n};
    for (int32_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;  // instance state change only (writer gone, disposed)
      // Fast path: the serialised bytes as they are. Slow path (an encoding we do not parse, or
      // a non-contiguous sample): deserialise into a qs_Envelope, as dds_take would.
      SerializedEnvelope fast(samples[i]);
      qs_Envelope slow{};
      bool have_slow = false;
      EnvelopeView view;
      if (fast.ok()) {
        view = fast.view();
      } else {
        if (!ddsi_serdata_to_sample(samples[i], &slow, nullptr, nullptr)) {
          empty_.fetch_add(1, std::memory_order_relaxed);  // cannot happen for data Cyclone accepted
          continue;
        }
        have_slow = true;
        deserialised_.fetch_add(1, std::memory_order_relaxed);
        view = EnvelopeView{slow.source ? slow.source : "", slow.sequence_number, slow.payload._buffer,
                            slow.payload._length};
      }
      struct FreeSlow {
        qs_Envelope* e;
        bool active;
        ~FreeSlow() {
          if (active) dds_sample_free(e, &qs_Envelope_desc, DDS_FREE_CONTENTS);
        }
      } free_slow{&slow, have_slow};
      Deliver(view, fn, &passed);
    }
    max_samples -= static_cast<size_t>(n);
    if (static_cast<size_t>(n) < want) break;
  }
  return passed;
}

void EnvelopeReader::Deliver(const EnvelopeView& view, const std::function<void(const EnvelopeView&)>& fn,
                             size_t* passed) {
  received_.fetch_add(1, std::memory_order_relaxed);
  auto it = last_sequence_.find(view.source);
  if (it == last_sequence_.end()) {
    last_sequence_.emplace(std::string(view.source), view.sequence);
  } else {
    if (view.sequence > it->second + 1) lost_.fetch_add(view.sequence - it->second - 1, std::memory_order_relaxed);
    it->second = view.sequence;  // lower: the source restarted
  }
  if (view.size == 0) {
    empty_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  fn(view);
  ++*passed;
}

ReaderCounters EnvelopeReader::counters() const {
  ReaderCounters c;
  c.received = received_.load(std::memory_order_relaxed);
  c.accepted = accepted_.load(std::memory_order_relaxed);
  c.empty = empty_.load(std::memory_order_relaxed);
  c.unparsable = unparsable_.load(std::memory_order_relaxed);
  c.lost = lost_.load(std::memory_order_relaxed);
  c.deserialised = deserialised_.load(std::memory_order_relaxed);
  return c;
}

int EnvelopeReader::matched_writers() const {
  dds_subscription_matched_status_t status;
  DdsCheck(dds_get_subscription_matched_status(reader_, &status), "dds_get_subscription_matched_status");
  return static_cast<int>(status.current_count);
}

uint64_t EnvelopeReader::rejected() const {
  dds_sample_rejected_status_t status;
  DdsCheck(dds_get_sample_rejected_status(reader_, &status), "dds_get_sample_rejected_status");
  return status.total_count;
}

int EnvelopeReader::alive_writers() const {
  dds_liveliness_changed_status_t status;
  DdsCheck(dds_get_liveliness_changed_status(reader_, &status), "dds_get_liveliness_changed_status");
  return static_cast<int>(status.alive_count);
}

bool EnvelopeReader::WaitForWriters(int n, std::chrono::milliseconds timeout) {
  if (match_waitset_ <= 0) {
    DdsCheck(dds_set_status_mask(reader_, DDS_SUBSCRIPTION_MATCHED_STATUS), "dds_set_status_mask");
    match_waitset_ = NewWaitset(*participant_);
    Attach(match_waitset_, reader_, 1, "reader");
  }
  return WaitUntil(*participant_, match_waitset_, timeout, topic_name_, [&] { return matched_writers() >= n; });
}

// ---------------------------------------------------------------------------------------------
// WaitGroup

WaitGroup::WaitGroup(Participant& participant) : participant_(&participant), waitset_(NewWaitset(participant)) {}

WaitGroup::~WaitGroup() { DdsCheckNoThrow(dds_delete(waitset_), "dds_delete(waitset)"); }

void WaitGroup::Add(const EnvelopeReader& reader) { Attach(waitset_, reader.read_condition(), 1, "read condition"); }

WaitResult WaitGroup::Wait(std::chrono::nanoseconds timeout) {
  if (participant_->shutdown_requested()) return WaitResult::kShutdown;
  dds_attach_t triggered[8];
  const dds_return_t n = DdsCheck(dds_waitset_wait(waitset_, triggered, 8, ToDdsDuration(timeout)), "dds_waitset_wait");
  if (participant_->shutdown_requested()) return WaitResult::kShutdown;
  return n > 0 ? WaitResult::kData : WaitResult::kTimeout;
}

}  // namespace qs
