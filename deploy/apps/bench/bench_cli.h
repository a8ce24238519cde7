// The one way a qs-bench subcommand reads its options: the flags it declared on cli, plus
// --log-level, from the arguments after "qs-bench <what>".
#pragma once

#include <string>
#include <vector>

#include "common/cli.h"

namespace qs::bench {

// Parses args with cli (ConfigError for a bad one, as every binary). False once --help has printed
// the usage: the subcommand then exits 0. Otherwise true, with logging set up at --log-level.
bool ParseSubcommand(CommandLine* cli, const std::vector<std::string>& args);

}  // namespace qs::bench
