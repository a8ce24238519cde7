// Checking Cyclone DDS return codes: every dds_* call in quadsearch goes through DdsCheck, so a
// failure names the call and Cyclone's own description of the code (dds_strretcode).
#pragma once

#include <dds/dds.h>

#include <stdexcept>
#include <string>

namespace qs {

// A DDS operation failed (not bad input from a peer: that is counted, never thrown).
class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "dds_create_topic(qs/rollout): Bad Parameter (-3)".
std::string DdsErrorMessage(const std::string& call, dds_return_t rc);

// Returns rc if it is not an error (entities and counts are >= 0); otherwise throws
// TransportError with DdsErrorMessage(call, rc).
inline dds_return_t DdsCheck(dds_return_t rc, const std::string& call) {
  if (rc < 0) throw TransportError(DdsErrorMessage(call, rc));
  return rc;
}

// For destructors, which must not throw: logs a failure as a warning and returns false.
bool DdsCheckNoThrow(dds_return_t rc, const std::string& call);

}  // namespace qs
