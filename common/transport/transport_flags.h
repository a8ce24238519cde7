// The DDS flags every service binary takes: --domain, --profile, --peers (each overriding the
// run config's transport field of the same name).
#pragma once

#include "common/cli.h"
#include "proto/config.pb.h"

namespace qs {

void AddTransportFlags(CommandLine* cli);
// Applies the given flags onto cfg, then validates it (ConfigError naming the field).
void ApplyTransportFlags(const CommandLine& cli, TransportConfig* cfg);

}  // namespace qs
