#include "common/cli.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "common/config/text_config.h"
#include "common/error.h"

namespace qs {

CommandLine::CommandLine(std::string program, std::string summary)
    : program_(std::move(program)), summary_(std::move(summary)) {}

void CommandLine::AddFlag(const std::string& name, const std::string& metavar, const std::string& help,
                          const std::string& default_value) {
  // The help text is this table: a default said twice, or a flag declared twice, is a bug of
  // the binary, caught by the test that runs every binary's --help.
  if (!default_value.empty() && help.find("default") != std::string::npos)
    throw std::logic_error(program_ + " " + name + ": the help text states a default and so does the flag");
  if (flags_.count(name)) throw std::logic_error(program_ + " " + name + ": declared twice");
  order_.push_back(name);
  flags_[name] = Flag{metavar, help, default_value, false, false};
}

void CommandLine::AddLogLevelFlag(const std::string& default_level) {
  AddFlag("--log-level", "LEVEL", "trace|debug|info|warn|error|off", default_level);
}

void CommandLine::AddRepeated(const std::string& name, const std::string& metavar, const std::string& help) {
  order_.push_back(name);
  flags_[name] = Flag{metavar, help, "", true, false};
}

void CommandLine::AddSwitch(const std::string& name, const std::string& help) {
  order_.push_back(name);
  flags_[name] = Flag{"", help, "", false, true};
}

void CommandLine::AddRunConfigFlags() {
  AddFlag("--config", "FILE", "run preset, protobuf text format (deploy/configs/*.pbtxt)");
  AddRepeated("--set", "KEY=VALUE", "override one config field, e.g. --set env.belief.l_emp=-1.5 (repeatable)");
}

bool CommandLine::ParseUnlessHelp(int argc, char** argv) {
  Parse(argc, argv);
  if (help_) std::cout << Usage();
  return !help_;
}

void CommandLine::Parse(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      help_ = true;
      continue;
    }
    if (arg.rfind("--", 0) != 0) {
      positional_.push_back(arg);
      continue;
    }
    std::string value;
    bool inline_value = false;
    if (const auto eq = arg.find('='); eq != std::string::npos) {
      value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
      inline_value = true;
    }
    const auto it = flags_.find(arg);
    if (it == flags_.end()) throw ConfigError(arg + ": unknown flag (see " + program_ + " --help)");
    const Flag& flag = it->second;
    if (flag.is_switch) {
      if (inline_value) throw ConfigError(arg + ": takes no value");
      values_[arg] = {"true"};
      continue;
    }
    if (!inline_value) {
      if (i + 1 >= argc) throw ConfigError(arg + ": missing value " + flag.metavar);
      // "--config --runs-dir x" is a forgotten value, not a file named "--runs-dir".
      if (std::string_view(argv[i + 1]).rfind("--", 0) == 0)
        throw ConfigError(arg + ": missing value " + flag.metavar + " (next is " + argv[i + 1] + "; write " + arg +
                          "=VALUE for a value that starts with --)");
      value = argv[++i];
    }
    auto& v = values_[arg];
    if (!flag.repeated && !v.empty()) throw ConfigError(arg + ": given more than once");
    v.push_back(value);
  }
}

std::string CommandLine::Usage() const {
  std::ostringstream os;
  os << "usage: " << program_ << " [flags]\n" << summary_ << "\n\nflags:\n";
  for (const auto& name : order_) {
    const Flag& f = flags_.at(name);
    std::string left = "  " + name + (f.metavar.empty() ? "" : " " + f.metavar);
    if (left.size() < 28) left.resize(28, ' ');
    os << left << " " << f.help;
    if (!f.default_value.empty()) os << " (default " << f.default_value << ")";
    os << "\n";
  }
  std::string help = "  --help";
  help.resize(28, ' ');
  os << help << " this text\n" << usage_note_;
  return os.str();
}

bool CommandLine::Given(const std::string& name) const {
  const auto it = values_.find(name);
  return it != values_.end() && !it->second.empty();
}

bool CommandLine::Has(const std::string& name) const {
  const auto it = values_.find(name);
  return (it != values_.end() && !it->second.empty()) || !flags_.at(name).default_value.empty();
}

std::string CommandLine::Get(const std::string& name) const {
  const auto it = values_.find(name);
  if (it != values_.end() && !it->second.empty()) return it->second.back();
  return flags_.at(name).default_value;
}

const std::vector<std::string>& CommandLine::GetAll(const std::string& name) const {
  static const std::vector<std::string> kEmpty;
  const auto it = values_.find(name);
  return it == values_.end() ? kEmpty : it->second;
}

int CommandLine::GetInt(const std::string& name) const {
  const std::string s = Get(name);
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || errno == ERANGE || v < INT32_MIN || v > INT32_MAX) {
    throw ConfigError(name + " " + s + ": expected an integer");
  }
  return static_cast<int>(v);
}

uint64_t CommandLine::GetU64(const std::string& name) const {
  const std::string s = Get(name);
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
  if (s.empty() || s[0] == '-' || *end != '\0' || errno == ERANGE) {
    throw ConfigError(name + " " + s + ": expected a non-negative integer");
  }
  return v;
}

double CommandLine::GetDouble(const std::string& name) const {
  const std::string s = Get(name);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0') throw ConfigError(name + " " + s + ": expected a number");
  return v;
}

bool CommandLine::GetSwitch(const std::string& name) const { return values_.count(name) > 0; }

RunConfig CommandLine::LoadRunConfig() const {
  RunConfig cfg;
  if (!GetAll("--config").empty()) LoadConfigFile(Get("--config"), &cfg);
  ApplyOverrides(GetAll("--set"), &cfg);
  return cfg;
}

RunConfig CommandLine::LoadRunConfigToResume() const {
  if (!GetAll("--config").empty() || !Given("--run")) return LoadRunConfig();
  const std::string saved = Get("--runs-dir") + "/" + Get("--run") + "/config.pbtxt";
  if (!std::filesystem::exists(saved)) return LoadRunConfig();
  return LoadRunConfigOr(saved);
}

RunConfig CommandLine::LoadRunConfigOr(const std::string& saved) const {
  if (!GetAll("--config").empty()) return LoadRunConfig();
  RunConfig cfg;
  LoadConfigFile(saved, &cfg);
  ApplyOverrides(GetAll("--set"), &cfg);
  return cfg;
}

std::string CommandLine::LoadModelFolder(const std::string& dir, RunConfig* cfg) const {
  const std::filesystem::path folder(dir);
  const std::string weights = (folder / "weights.pb").string(), config = (folder / "config.pbtxt").string();
  if (!std::filesystem::is_regular_file(weights)) throw ConfigError("--policy " + dir + ": a folder without weights.pb");
  if (GetAll("--config").empty() && !std::filesystem::is_regular_file(config)) {
    throw ConfigError("--policy " + dir + ": a folder without config.pbtxt");
  }
  *cfg = LoadRunConfigOr(config);
  return weights;
}

int RunMain(const char* program, int (*real_main)(int, char**), int argc, char** argv) {
  try {
    return real_main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return 1;
  }
}

}  // namespace qs
