#include "common/transport/qos.h"

#include <cmath>

#include "common/transport/dds_check.h"

namespace qs {
namespace {

dds_duration_t Milliseconds(int64_t ms) { return DDS_MSECS(ms); }

dds_duration_t Seconds(double s) { return static_cast<dds_duration_t>(std::llround(s * 1e9)); }

}  // namespace

Qos NewQos() {
  dds_qos_t* qos = dds_create_qos();
  if (!qos) throw TransportError("dds_create_qos: out of memory");
  return Qos(qos);
}

Qos RolloutQos(const TransportConfig& cfg) {
  Qos qos = NewQos();
  dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, Milliseconds(cfg.write_timeout_ms()));
  dds_qset_durability(qos.get(), DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_ALL, 0);
  // Bound the total (not per source): the reader's memory is what must stay bounded, whatever
  // the number of actors.
  const int32_t depth = cfg.rollout_queue_depth();
  dds_qset_resource_limits(qos.get(), depth, DDS_LENGTH_UNLIMITED, depth);
  return qos;
}

Qos LatestValueQos(const TransportConfig& cfg) {
  Qos qos = NewQos();
  dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, Milliseconds(cfg.write_timeout_ms()));
  dds_qset_durability(qos.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, 1);
  // What the writer keeps for late joiners: the latest sample of each source.
  dds_qset_durability_service(qos.get(), 0, DDS_HISTORY_KEEP_LAST, 1, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
                              DDS_LENGTH_UNLIMITED);
  return qos;
}

Qos StreamQos(const TransportConfig& cfg) {
  Qos qos = NewQos();
  dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, Milliseconds(cfg.write_timeout_ms()));
  dds_qset_durability(qos.get(), DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, cfg.history_depth());
  return qos;
}

Qos StatusQos(const TransportConfig& cfg) {
  Qos qos = StreamQos(cfg);
  // Offered (writer) and requested (reader) leases are equal, so they always match.
  dds_qset_liveliness(qos.get(), DDS_LIVELINESS_AUTOMATIC, Seconds(cfg.liveliness_lease_s()));
  return qos;
}

Qos ChannelQos(Channel channel, const TransportConfig& cfg) {
  switch (channel) {
    case Channel::kRollout: return RolloutQos(cfg);
    case Channel::kRun:
    case Channel::kWeights: return LatestValueQos(cfg);
    case Channel::kMetrics:
    case Channel::kEpisode: return StreamQos(cfg);
    case Channel::kStatus: return StatusQos(cfg);
  }
  throw TransportError("ChannelQos: unknown channel");
}

Qos PartitionQos(const std::string& run_id) {
  Qos qos = NewQos();
  dds_qset_partition1(qos.get(), run_id.c_str());
  return qos;
}

}  // namespace qs
