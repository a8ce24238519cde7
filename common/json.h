// A JSON string literal for hand-written JSON lines (metrics.jsonl, qs-replay stats --json):
// quotes, backslashes and control characters escaped, since paths and error messages may hold
// any of them. Bytes >= 0x80 pass through (UTF-8 stays UTF-8).
#pragma once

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

}  // namespace qs
