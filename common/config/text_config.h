// Loading run presets (protobuf text format) and applying --set key.path=value overrides.
//
// Every binary reads its configuration the same way: LoadConfigFile parses a .pbtxt against the
// schema of proto/config.proto, then ApplyOverride applies each --set in order. Unknown keys,
// unparsable values and malformed files throw qs::ConfigError with a one-line message naming the
// key or the file, line and column. Range checks belong to the component that owns the fields
// (ValidateScenario, ValidateEnv, ...), which use RequireRange below so that every message has
// the same shape: "<field> = <value> is out of range: allowed <range>".
#pragma once

#include <google/protobuf/message.h>

#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "common/error.h"

namespace qs {

// Parses protobuf text format into msg (which is cleared first). source names the text in errors.
void ParseTextConfig(const std::string& text, const std::string& source, google::protobuf::Message* msg);

// Reads and parses a file; IoError if it cannot be read, ConfigError if it does not parse.
void LoadConfigFile(const std::string& path, google::protobuf::Message* msg);

// Applies "a.b.c=value" to msg. Nested messages are created as needed. Repeated fields are not
// addressable (none of the run configuration is repeated).
void ApplyOverride(std::string_view assignment, google::protobuf::Message* msg);
void ApplyOverrides(const std::vector<std::string>& assignments, google::protobuf::Message* msg);

// Text format of msg, with defaults omitted (what is explicitly set).
std::string ToTextConfig(const google::protobuf::Message& msg);

template <typename T>
void RequireRange(std::string_view field, T value, T lo, T hi) {
  if (!(value >= lo && value <= hi)) {  // written so that NaN fails too
    std::ostringstream os;
    os << field << " = " << value << " is out of range: allowed " << lo << " .. " << hi;
    throw ConfigError(os.str());
  }
}

// For constraints between fields: throws "<field> = <value>: <requirement>" unless ok.
template <typename T>
void Require(bool ok, std::string_view field, T value, std::string_view requirement) {
  if (!ok) {
    std::ostringstream os;
    os << field << " = " << value << ": " << requirement;
    throw ConfigError(os.str());
  }
}

}  // namespace qs
