// The two pieces of the JSON that is written by hand (qs-eval's summary.json, qs-replay stats
// --json); metrics.jsonl and other protobuf messages go through protobuf's JSON printer instead.
//
// JsonQuote: a JSON string literal: quotes, backslashes and control characters escaped, since
// paths and error messages may hold any of them. Bytes >= 0x80 pass through (UTF-8 stays UTF-8).
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>

namespace qs {

inline std::string JsonQuote(std::string_view s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

// A JSON number printed with the printf format fmt (a %g one), or null: JSON has no NaN or
// infinity, and a value from elsewhere (a damaged file) may be either.
inline std::string JsonNumber(double v, const char* fmt = "%.9g") {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

}  // namespace qs
