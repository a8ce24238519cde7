#include "common/transport/participant.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <map>
#include <vector>

#include <dds/ddsi/ddsi_serdata.h>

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

// The participant QoS properties of the OMG DDS Security specification (section 9.3) for
// Cyclone's built-in plugins: PKI-DH authentication, permissions access control, AES-GCM crypto.
void SetSecurityProperties(dds_qos_t* qos, const KeystoreFiles& f) {
  const std::string plugins = SecurityPluginDir();
  const auto plugin = [&](const char* kind, const char* lib, const char* init, const char* fini) {
    const std::string prefix = std::string("dds.sec.") + kind + ".library.";
    dds_qset_prop(qos, (prefix + "path").c_str(), (plugins + "/" + lib).c_str());
    dds_qset_prop(qos, (prefix + "init").c_str(), init);
    dds_qset_prop(qos, (prefix + "finalize").c_str(), fini);
  };
  plugin("auth", "libdds_security_auth.so", "init_authentication", "finalize_authentication");
  plugin("access", "libdds_security_ac.so", "init_access_control", "finalize_access_control");
  plugin("crypto", "libdds_security_crypto.so", "init_crypto", "finalize_crypto");
  dds_qset_prop(qos, "dds.sec.auth.identity_ca", ("file:" + f.identity_ca).c_str());
  dds_qset_prop(qos, "dds.sec.auth.identity_certificate", ("file:" + f.certificate).c_str());
  dds_qset_prop(qos, "dds.sec.auth.private_key", ("file:" + f.private_key).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions_ca", ("file:" + f.permissions_ca).c_str());
  dds_qset_prop(qos, "dds.sec.access.governance", ("file:" + f.governance).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions", ("file:" + f.permissions).c_str());
}

void ReleaseDomain(uint32_t domain_id) {
  std::lock_guard<std::mutex> lock(g_domains_mutex);
  auto it = g_domains.find(domain_id);
  if (it == g_domains.end() || --it->second.users > 0) return;
  if (it->second.domain > 0) DdsCheckNoThrow(dds_delete(it->second.domain), "dds_delete(domain)");
  g_domains.erase(it);
}

}  // namespace

Participant::Participant(const TransportConfig& cfg, const std::string& name, const SecurityConfig& security)
    : domain_id_(cfg.domain_id()), secured_(security.enabled()) {
  ValidateTransport(cfg);
  // Before the domain exists: a bad keystore is a ConfigError naming the file, and nothing starts.
  const KeystoreFiles files = secured_ ? CheckKeystore(security) : KeystoreFiles{};
  AcquireDomain(domain_id_, CycloneConfig(cfg));
  try {
    Qos qos = NewQos();
    if (!name.empty()) dds_qset_entity_name(qos.get(), name.c_str());
    if (secured_) SetSecurityProperties(qos.get(), files);
    const dds_entity_t pp = dds_create_participant(domain_id_, qos.get(), nullptr);
    if (pp < 0 && secured_) {
      throw TransportError(DdsErrorMessage("dds_create_participant", pp) + " as identity " + security.identity +
                           " of keystore " + security.keystore +
                           " (its files passed qs's checks; Cyclone's security plugins refused them: run with "
                           "CYCLONEDDS_URI tracing for the reason)");
    }
    participant_ = DdsCheck(pp, "dds_create_participant");
    if (secured_) spdlog::info("DDS Security: identity {} of keystore {}", security.identity, security.keystore);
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

namespace {

// Takes and drops every sample queued in every reader below entity (subscribers, then readers;
// a take on an entity that is not a reader is refused and ignored).
void DrainReaders(dds_entity_t entity) {
  const dds_return_t count = dds_get_children(entity, nullptr, 0);  // how many there are
  if (count <= 0) return;
  std::vector<dds_entity_t> children(static_cast<size_t>(count));
  const dds_return_t n = dds_get_children(entity, children.data(), children.size());
  for (dds_return_t i = 0; i < std::min<dds_return_t>(n, count); ++i) {
    ddsi_serdata* samples[16] = {};
    dds_sample_info_t infos[16];
    dds_return_t got = 0;
    while ((got = dds_takecdr(children[i], samples, 16, infos, DDS_ANY_STATE)) > 0) {
      for (dds_return_t k = 0; k < got; ++k) ddsi_serdata_unref(samples[k]);
    }
    if (got < 0) DrainReaders(children[i]);  // not a reader: a subscriber holds readers
  }
}

}  // namespace

void Participant::StopReceiving() noexcept {
  DdsCheckNoThrow(dds_domain_set_deafmute(participant_, /*deaf=*/true, /*mute=*/false, DDS_INFINITY),
                  "dds_domain_set_deafmute");
  DrainReaders(participant_);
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
