#include "deploy/apps/bench/bench_cli.h"

#include "common/logging.h"

namespace qs::bench {

bool ParseSubcommand(CommandLine* cli, const std::vector<std::string>& args) {
  cli->AddLogLevelFlag();
  std::vector<std::string> argv_s{"qs-bench"};  // argv[0]: the parser skips it
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  if (!cli->ParseUnlessHelp(static_cast<int>(argv.size()), argv.data())) return false;
  SetupLogging("qs-bench", cli->Get("--log-level"));
  return true;
}

}  // namespace qs::bench
