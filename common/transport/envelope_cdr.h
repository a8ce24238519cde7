// The serialised form of a qs::Envelope (proto/envelope.idl, @final), read in place: what
// EnvelopeReader does with every sample Cyclone hands it (dds_takecdr), so a chunk is not copied
// into a deserialised envelope first. A pure function of the bytes, so it is fuzzed on its own
// (tests/fuzz/envelope_fuzz.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace qs {

// One received envelope; the pointers point into the bytes it was parsed from (for a sample from
// Cyclone: its loaned data, valid only during the callback it is passed to).
struct EnvelopeView {
  std::string_view source;
  uint64_t sequence = 0;
  const uint8_t* data = nullptr;
  size_t size = 0;
};

// data[0, size): a 4-byte encoding header (0 0 = CDR big-endian, 0 1 little-endian, 0 6 / 0 7
// XCDR2), then the string source (uint32 length including the NUL, its bytes), the uint64
// sequence number (aligned to 8 in XCDR1, 4 in XCDR2), the uint32 payload length and the payload.
// True and *view set if the bytes hold all of that; false (view unspecified) otherwise. Never
// reads outside [data, data + size).
bool ParseEnvelopeCdr(const uint8_t* data, size_t size, EnvelopeView* view);

}  // namespace qs
