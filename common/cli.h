// Command-line parsing shared by every binary: declared flags only, one-line errors.
//
//   CommandLine cli("qs-render", "writes pictures of generated worlds");
//   cli.AddFlag("--seed", "S", "world seed", "1");
//   cli.AddRunConfigFlags();            // --config FILE, --set key.path=value (repeatable)
//   if (!cli.ParseUnlessHelp(argc, argv)) return 0;  // ConfigError "--seedd: unknown flag (see --help)"
//   const uint64_t seed = cli.GetU64("--seed");
//   RunConfig cfg = cli.LoadRunConfig(); // preset file (if any) + overrides, in order
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "proto/config.pb.h"

namespace qs {

class CommandLine {
 public:
  CommandLine(std::string program, std::string summary);

  // A flag taking a value; default_value empty means "not set unless given". Usage() prints
  // "(default V)" after the help, so the help text itself must not name a default then
  // (std::logic_error); a default that depends on the machine (its cores) is said in words in the
  // help and computed by the binary, so that --help reads the same everywhere.
  void AddFlag(const std::string& name, const std::string& metavar, const std::string& help,
               const std::string& default_value = "");
  // A flag that may be given several times (collects values in order).
  void AddRepeated(const std::string& name, const std::string& metavar, const std::string& help);
  // A boolean switch.
  void AddSwitch(const std::string& name, const std::string& help);
  void AddRunConfigFlags();
  // --log-level LEVEL, the same in every binary (SetupLogging, common/logging.h, reads it).
  void AddLogLevelFlag(const std::string& default_level = "info");

  // ConfigError for an unknown flag, a missing value or a repeated single flag. Arguments not
  // starting with "--" are positional.
  void Parse(int argc, char** argv);
  // Parse(), then false once --help has printed Usage() to stdout: the binary then exits 0.
  [[nodiscard]] bool ParseUnlessHelp(int argc, char** argv);
  // Text Usage() prints after the flags: positional arguments, subcommands.
  void AddUsageNote(const std::string& text) { usage_note_ += text; }

  bool help() const { return help_; }
  std::string Usage() const;
  bool Has(const std::string& name) const;    // given, or with a default
  bool Given(const std::string& name) const;  // given on the command line
  std::string Get(const std::string& name) const;
  const std::vector<std::string>& GetAll(const std::string& name) const;
  int GetInt(const std::string& name) const;           // ConfigError naming the flag if not an int
  uint64_t GetU64(const std::string& name) const;
  double GetDouble(const std::string& name) const;
  bool GetSwitch(const std::string& name) const;
  const std::vector<std::string>& positional() const { return positional_; }

  // --config FILE (or a default-constructed RunConfig) with every --set applied in order.
  RunConfig LoadRunConfig() const;
  // For a run being resumed: without --config, the run's own saved config
  // (<--runs-dir>/<--run>/config.pbtxt, if it exists) with every --set applied, so that resuming
  // continues the same run; otherwise LoadRunConfig(). The program must define --run and --runs-dir.
  RunConfig LoadRunConfigToResume() const;
  // Without --config, the config file `saved` (which must exist) with every --set applied;
  // otherwise LoadRunConfig(). E.g. a warm start from models/NAME uses its config.pbtxt.
  RunConfig LoadRunConfigOr(const std::string& saved) const;
  // A shipped model folder (models/NAME) given as --policy: returns its weights.pb and sets *cfg
  // to its run's config (config.pbtxt through LoadRunConfigOr: --config wins, --set applies).
  // ConfigError naming the folder when it lacks either file.
  std::string LoadModelFolder(const std::string& dir, RunConfig* cfg) const;

 private:
  struct Flag {
    std::string metavar, help, default_value;
    bool repeated = false, is_switch = false;
  };
  std::string program_, summary_, usage_note_;
  std::vector<std::string> order_;
  std::map<std::string, Flag> flags_;
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positional_;
  bool help_ = false;
};

// The body of every binary's main(): runs real_main and turns an escaping exception into the
// one-line error "<program>: <what>" on stderr with exit code 1.
int RunMain(const char* program, int (*real_main)(int, char**), int argc, char** argv);

}  // namespace qs
