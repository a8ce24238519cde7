#include "common/transport/participant.h"

#include <map>

#include "common/error.h"
#include "common/transport/dds_check.h"
#include "common/transport/qos.h"
#include "common/transport/transport_config.h"
#include "proto/envelope.h"

namespace qs {
namespace {

// The domains this process opened with an explicit configuration, so that several Participants
// (tests, or a tool that runs two roles) share one and the last one deletes it.
struct DomainUse {
  dds_entity_t domain = 0;  // 0: created implicitly by dds_create_participant (config "")
  std::string config;
  int users = 0;
};
std::mutex g_domains_mutex;
std::map<uint32_t, DomainUse> g_domains;

void AcquireDomain(uint32_t domain_id, const std::string& config) {
  std::lock_guard<std::mutex> lock(g_domains_mutex);
  DomainUse& use = g_domains[domain_id];
  if (use.users > 0) {
    if (use.config != config) {
      throw ConfigError("transport.profile: domain " + std::to_string(domain_id) +
                        " is already open in this process with another configuration");
    }
    ++use.users;
    return;
  }
  if (!config.empty()) {
    const dds_entity_t domain = dds_create_domain(domain_id, config.c_str());
    if (domain < 0) {
      g_domains.erase(domain_id);
      throw TransportError(DdsErrorMessage("dds_create_domain(" + std::to_string(domain_id) + ")", domain) +
                           " (is the profile valid Cyclone DDS XML? run with CYCLONEDDS_URI tracing for details)");
    }
    use.domain = domain;
  }
  use.config = config;
  use.users = 1;
}

void ReleaseDomain(uint32_t domain_id) {
  std::lock_guard<std::mutex> lock(g_domains_mutex);
  auto it = g_domains.find(domain_id);
  if (it == g_domains.end() || --it->second.users > 0) return;
  if (it->second.domain > 0) DdsCheckNoThrow(dds_delete(it->second.domain), "dds_delete(domain)");
  g_domains.erase(it);
}

}  // namespace

Participant::Participant(const TransportConfig& cfg, const std::string& name) : domain_id_(cfg.domain_id()) {
  ValidateTransport(cfg);
  AcquireDomain(domain_id_, CycloneConfig(cfg));
  try {
    Qos qos = NewQos();
    if (!name.empty()) dds_qset_entity_name(qos.get(), name.c_str());
    participant_ = DdsCheck(dds_create_participant(domain_id_, qos.get(), nullptr), "dds_create_participant");
    guard_ = DdsCheck(dds_create_guardcondition(participant_), "dds_create_guardcondition");
  } catch (...) {
    Release();
    throw;
  }
}

Participant::~Participant() { Release(); }

void Participant::Release() {
  // Deleting the participant deletes its children: topics, guard condition, and any endpoint
  // still open (which is a contract violation by the owner, but must not leak).
  if (participant_ > 0) DdsCheckNoThrow(dds_delete(participant_), "dds_delete(participant)");
  participant_ = 0;
  ReleaseDomain(domain_id_);
}

dds_entity_t Participant::topic(Channel channel) {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  dds_entity_t& topic = topics_[static_cast<int>(channel)];
  if (topic <= 0) {
    // No topic QoS: readers and writers set theirs completely (qos.h), so nothing is inherited.
    topic = DdsCheck(dds_create_topic(participant_, &qs_Envelope_desc, TopicName(channel), nullptr, nullptr),
                     std::string("dds_create_topic(") + TopicName(channel) + ")");
  }
  return topic;
}

void Participant::RequestShutdown() {
  shutdown_.store(true, std::memory_order_release);
  DdsCheck(dds_set_guardcondition(guard_, true), "dds_set_guardcondition");
}

}  // namespace qs
