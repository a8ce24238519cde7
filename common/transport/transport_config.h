// Checks and interpretation of TransportConfig (proto/transport_config.proto) and of run ids.
#pragma once

#include <string>
#include <string_view>

#include "proto/transport_config.pb.h"

namespace qs {

// ConfigError naming the first field out of range, e.g.
// "transport.rollout_queue_depth = 0 is out of range: allowed 1 .. 100000".
void ValidateTransport(const TransportConfig& cfg);

// A run id is also the DDS partition of the run: 1 .. 64 characters of [A-Za-z0-9._-] (so never
// a partition wildcard such as '*' or '?'). ConfigError naming field otherwise.
void ValidateRunId(const std::string& run_id, std::string_view field = "run_id");

// The built-in copies of common/transport/profiles/cyclonedds-{local,multihost}.xml (embedded at build time, so a
// binary needs no files to find): name "local" or "multihost"; ConfigError otherwise.
const std::string& BuiltinProfile(std::string_view name);

// The configuration string for dds_create_domain from cfg.profile (see its comment in
// proto/transport_config.proto) followed by one XML fragment with cfg.peers, if any. Empty when Cyclone
// should configure itself ("env" and no peers). ConfigError if a profile file does not exist.
std::string CycloneConfig(const TransportConfig& cfg);

}  // namespace qs
