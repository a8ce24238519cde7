// CRC-32C (Castagnoli, polynomial 0x1EDC6F41, reflected 0x82F63B78), as in iSCSI (RFC 3720),
// ext4, leveldb and TFRecord files, and the "masked" form that record files store.
//
// Value() uses the SSE4.2 crc32 instruction where the CPU has it (checked once at run time, so a
// binary built without -march=native still gets it) and a slicing-by-8 table otherwise; both give
// the same result on every machine. Thread-safe: pure functions over immutable tables.
#pragma once

#include <cstddef>
#include <cstdint>

namespace qs::crc32c {

// The CRC of data[0, n) appended to a message whose CRC is init_crc (0 for an empty message):
// Extend(Extend(0, a), b) == Value(a ‖ b).
uint32_t Extend(uint32_t init_crc, const void* data, size_t n);
inline uint32_t Value(const void* data, size_t n) { return Extend(0, data, n); }

// The table path, whatever the CPU: for tests that compare the two paths.
uint32_t ExtendPortable(uint32_t init_crc, const void* data, size_t n);
// Whether Extend uses the crc32 instruction on this machine.
bool HardwareAccelerated();

// Why masking: the CRC of a string that itself contains CRCs (a record file stored inside a
// record, say) is weak, so stored CRCs are rotated and offset (leveldb, TFRecord, TensorBoard).
constexpr uint32_t kMaskDelta = 0xa282ead8u;
constexpr uint32_t Mask(uint32_t crc) { return ((crc >> 15) | (crc << 17)) + kMaskDelta; }
constexpr uint32_t Unmask(uint32_t masked) {
  const uint32_t rot = masked - kMaskDelta;
  return (rot >> 17) | (rot << 15);
}

}  // namespace qs::crc32c
