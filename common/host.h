// Facts about this host and this process: the host name for heartbeats and logs, and where the
// running binary lives (the launchers and benchmarks start their sibling binaries from there).
#pragma once

#include <unistd.h>

#include <climits>
#include <filesystem>
#include <string>

#include "common/error.h"

namespace qs {

// "unknown" if the system will not say.
inline std::string HostName() {
  char buf[256] = {0};
  return gethostname(buf, sizeof(buf) - 1) == 0 ? std::string(buf) : std::string("unknown");
}

// The absolute path of the running executable; IoError if /proc/self/exe cannot be read.
inline std::string SelfExecutable() {
  char buf[PATH_MAX] = {0};
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) throw IoError("cannot find this program's own path (/proc/self/exe)");
  return std::string(buf, static_cast<size_t>(n));
}

// The folder of the running executable: build/<preset>/bin for every qs-* binary.
inline std::string SelfDirectory() { return std::filesystem::path(SelfExecutable()).parent_path().string(); }

}  // namespace qs
