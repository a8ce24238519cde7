// Error types shared by every quadsearch component.
//
// Bad input (configs, command lines, files, messages) is reported by throwing one of these with a
// one-line message that names the offending field, flag or file; binaries catch them in main,
// print the message and exit non-zero. Programming errors use assertions, not these.
#pragma once

#include <stdexcept>
#include <string>

namespace qs {

// A configuration value outside its allowed range, an unknown key, or an unparsable preset.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Anything the world generator cannot satisfy for a (scenario, seed) pair.
class GenerationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file that cannot be read, written or parsed.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace qs
