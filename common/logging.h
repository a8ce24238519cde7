// One logging setup for every binary: spdlog to stderr, "[time] [level] [component] message".
#pragma once

#include <spdlog/spdlog.h>

#include <string>

namespace qs {

// Sets the default logger's name (the component, e.g. "actor-3") and level
// ("trace" | "debug" | "info" | "warn" | "error" | "off"); ConfigError on an unknown level.
void SetupLogging(const std::string& component, const std::string& level = "info");

}  // namespace qs
