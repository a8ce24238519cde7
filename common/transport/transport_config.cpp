#include "common/transport/transport_config.h"

#include <filesystem>
#include <sstream>

#include "common/config/text_config.h"
#include "common/error.h"

namespace qs {
namespace builtin_profiles {
extern const std::string kLocal;
extern const std::string kMultihost;
}  // namespace builtin_profiles

namespace {

bool IsRunIdChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
         c == '-';
}

// Host names and IPv4/IPv6 addresses, optionally with :port; nothing that needs XML escaping.
bool IsPeerChar(char c) { return IsRunIdChar(c) || c == ':' || c == '[' || c == ']'; }

std::vector<std::string> SplitPeers(const std::string& peers) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(peers);
  while (std::getline(in, item, ',')) {
    const size_t b = item.find_first_not_of(' ');
    const size_t e = item.find_last_not_of(' ');
    if (b != std::string::npos) out.push_back(item.substr(b, e - b + 1));
  }
  return out;
}

}  // namespace

void ValidateTransport(const TransportConfig& cfg) {
  RequireRange("transport.domain_id", cfg.domain_id(), 0u, 230u);
  Require(!cfg.profile().empty(), "transport.profile", "\"\"", "must be local, multihost, env, a file or XML");
  RequireRange("transport.max_policy_lag", cfg.max_policy_lag(), 0, 1000);
  RequireRange("transport.rollout_queue_depth", cfg.rollout_queue_depth(), 1, 100000);
  RequireRange("transport.write_timeout_ms", cfg.write_timeout_ms(), 1, 600000);
  RequireRange("transport.history_depth", cfg.history_depth(), 1, 100000);
  RequireRange("transport.heartbeat_period_s", cfg.heartbeat_period_s(), 0.01f, 3600.0f);
  RequireRange("transport.liveliness_lease_s", cfg.liveliness_lease_s(), 0.05f, 36000.0f);
  Require(cfg.liveliness_lease_s() > cfg.heartbeat_period_s(), "transport.liveliness_lease_s",
          cfg.liveliness_lease_s(), "must be longer than transport.heartbeat_period_s");
  Require(cfg.obs_codec() == "zstd" || cfg.obs_codec() == "none", "transport.obs_codec", "\"" + cfg.obs_codec() + "\"",
          "must be zstd or none");
  RequireRange("transport.zstd_level", cfg.zstd_level(), 1, 19);
  for (const std::string& peer : SplitPeers(cfg.peers())) {
    for (char c : peer) Require(IsPeerChar(c), "transport.peers", peer, "a host name or address (with :port)");
  }
}

void ValidateRunId(const std::string& run_id, std::string_view field) {
  Require(!run_id.empty() && run_id.size() <= 64, field, "\"" + run_id + "\"", "must have 1 .. 64 characters");
  for (char c : run_id) {
    Require(IsRunIdChar(c), field, "\"" + run_id + "\"", "may contain only A-Z a-z 0-9 . _ -");
  }
}

const std::string& BuiltinProfile(std::string_view name) {
  if (name == "local") return builtin_profiles::kLocal;
  if (name == "multihost") return builtin_profiles::kMultihost;
  throw ConfigError("transport.profile = " + std::string(name) + ": no such built-in profile (local, multihost)");
}

std::string CycloneConfig(const TransportConfig& cfg) {
  const std::string& profile = cfg.profile();
  std::string out;
  if (profile == "local" || profile == "multihost") {
    out = BuiltinProfile(profile);
  } else if (profile == "env") {
    // Cyclone reads CYCLONEDDS_URI itself only for implicitly created domains; pass it on so
    // that peers below can be appended to it.
    const char* uri = std::getenv("CYCLONEDDS_URI");
    out = uri ? uri : "";
  } else if (!profile.empty() && profile.front() == '<') {
    out = profile;
  } else {
    const std::string path = profile.rfind("file://", 0) == 0 ? profile.substr(7) : profile;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
      throw ConfigError("transport.profile = " + profile + ": no such file");
    }
    out = "file://" + std::filesystem::absolute(path).string();
  }
  const std::vector<std::string> peers = SplitPeers(cfg.peers());
  if (!peers.empty()) {
    std::string fragment = "<CycloneDDS><Domain Id=\"any\"><Discovery><Peers>";
    for (const std::string& peer : peers) fragment += "<Peer Address=\"" + peer + "\"/>";
    fragment += "</Peers></Discovery></Domain></CycloneDDS>";
    out += out.empty() ? fragment : "," + fragment;
  }
  return out;
}

}  // namespace qs
