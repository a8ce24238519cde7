#include "common/transport/transport_flags.h"

#include "common/transport/transport_config.h"

namespace qs {

void AddTransportFlags(CommandLine* cli) {
  cli->AddFlag("--domain", "ID", "DDS domain id (transport.domain_id)");
  cli->AddFlag("--profile", "P", "Cyclone profile: local | multihost | env | FILE (transport.profile)");
  cli->AddFlag("--peers", "LIST", "extra unicast peers, comma-separated (transport.peers)");
}

void ApplyTransportFlags(const CommandLine& cli, TransportConfig* cfg) {
  if (cli.Has("--domain")) cfg->set_domain_id(static_cast<uint32_t>(cli.GetU64("--domain")));
  if (cli.Has("--profile")) cfg->set_profile(cli.Get("--profile"));
  if (cli.Has("--peers")) cfg->set_peers(cli.Get("--peers"));
  ValidateTransport(*cfg);
}

}  // namespace qs
