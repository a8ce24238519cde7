// The decoding path of compressed observations (common/rollout/obs_codec.h) on arbitrary bytes:
// what a chunk's payload claims, checked against the shape of envelope_fuzz's tiny network, then
// the decoding into a buffer of exactly that size (ASan catches a write past it).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "common/rollout/obs_codec.h"

namespace {

constexpr size_t kObsBytes = 4 * 3 * 36 * 36;  // 4 steps, 3 planes of 36 x 36

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string payload(reinterpret_cast<const char*>(data), size);
  if (qs::CheckPayloadClaim(qs::OBS_ZSTD, payload, kObsBytes) == qs::PayloadProblem::kNone) {
    std::vector<uint8_t> dst(kObsBytes);
    (void)qs::DecodeObservations(qs::OBS_ZSTD, payload, dst.data(), dst.size());
  }
  // A lying header must not matter either: decode whatever it claims, into the declared size.
  std::vector<uint8_t> small(kObsBytes / 4);
  (void)qs::DecodeObservations(qs::OBS_ZSTD, payload, small.data(), small.size());
  return 0;
}
