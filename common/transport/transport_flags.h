// The DDS flags every service binary takes: --domain, --profile, --peers (each overriding the
// run config's transport field of the same name), and DDS Security's --keystore and --identity.
#pragma once

#include <string>

#include "common/cli.h"
#include "common/transport/keystore.h"
#include "proto/transport_config.pb.h"

namespace qs {

void AddTransportFlags(CommandLine* cli);
// Applies the given flags onto cfg, then validates it (ConfigError naming the field).
void ApplyTransportFlags(const CommandLine& cli, TransportConfig* cfg);

// The process's security: --keystore DIR (or, without the flag, $QS_KEYSTORE, as SROS2 reads
// ROS_SECURITY_KEYSTORE) and --identity NAME (default default_identity, this role's own name,
// e.g. "actor-3"). Without a keystore: disabled, and --identity alone is an error (it would
// silently mean nothing). With one, its files are checked now (CheckKeystore), so a bad keystore
// stops the process before anything starts, with a line naming the file.
SecurityConfig SecurityFromFlags(const CommandLine& cli, const std::string& default_identity);

}  // namespace qs
