// The name of this host, for heartbeats and logs ("unknown" if the system will not say).
#pragma once

#include <unistd.h>

#include <string>

namespace qs {

inline std::string HostName() {
  char buf[256] = {0};
  return gethostname(buf, sizeof(buf) - 1) == 0 ? std::string(buf) : std::string("unknown");
}

}  // namespace qs
