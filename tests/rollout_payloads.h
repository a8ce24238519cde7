// Hostile observation payloads for the tests of the decoding path (ChunkIntakeTest,
// HostileInputTest): zstd frames that lie about their size.
#pragma once

#include <zstd.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace qs::testing {

// A zstd frame of n zero bytes whose header then claims `claim` bytes instead: its frame content
// size field (4 or 8 bytes for the sizes used here, RFC 8878 §3.1.1.1) is overwritten, capped at
// what the field holds.
inline std::string ZstdFrameClaiming(size_t n, uint64_t claim) {
  const std::vector<char> zeros(n, 0);
  std::string frame(ZSTD_compressBound(n), '\0');
  frame.resize(ZSTD_compress(frame.data(), frame.size(), zeros.data(), n, 1));
  const auto fhd = static_cast<uint8_t>(frame.at(4));  // after the 4-byte magic number
  const int fcs_flag = fhd >> 6, single_segment = (fhd >> 5) & 1, dict_flag = fhd & 3;
  const int dict_bytes[] = {0, 1, 2, 4};
  const int fcs_bytes[] = {single_segment ? 1 : 0, 2, 4, 8};
  const size_t at = 5 + (single_segment ? 0 : 1) + dict_bytes[dict_flag];
  const int width = fcs_bytes[fcs_flag];
  if (width < 4) throw std::logic_error("ZstdFrameClaiming: use n >= 65792 for a 4-byte size field");
  if (width == 4 && claim > 0xffffffffu) claim = 0xffffffffu;
  for (int i = 0; i < width; ++i) frame[at + i] = static_cast<char>((claim >> (8 * i)) & 0xff);
  return frame;
}

}  // namespace qs::testing
