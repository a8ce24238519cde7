#include "common/transport/dds_check.h"

#include <spdlog/spdlog.h>

namespace qs {

std::string DdsErrorMessage(const std::string& call, dds_return_t rc) {
  return call + ": " + dds_strretcode(rc) + " (" + std::to_string(rc) + ")";
}

bool DdsCheckNoThrow(dds_return_t rc, const std::string& call) {
  if (rc >= 0) return true;
  spdlog::warn("{}", DdsErrorMessage(call, rc));
  return false;
}

}  // namespace qs
