#include "common/io/crc32c.h"

#include <array>
#include <cstring>

#if defined(__x86_64__)
#include <nmmintrin.h>
#endif

namespace qs::crc32c {
namespace {

constexpr uint32_t kPoly = 0x82F63B78u;  // reflected Castagnoli polynomial

// kTables[k][b]: the CRC contribution of byte b followed by k zero bytes (slicing-by-8).
constexpr std::array<std::array<uint32_t, 256>, 8> MakeTables() {
  std::array<std::array<uint32_t, 256>, 8> t{};
  for (uint32_t b = 0; b < 256; ++b) {
    uint32_t c = b;
    for (int i = 0; i < 8; ++i) c = (c >> 1) ^ ((c & 1u) ? kPoly : 0u);
    t[0][b] = c;
  }
  for (int k = 1; k < 8; ++k)
    for (uint32_t b = 0; b < 256; ++b) t[k][b] = (t[k - 1][b] >> 8) ^ t[0][t[k - 1][b] & 0xffu];
  return t;
}
constexpr auto kTables = MakeTables();

uint64_t LoadLe64(const uint8_t* p) {
  uint64_t v;
  std::memcpy(&v, p, 8);
#if __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
  v = __builtin_bswap64(v);
#endif
  return v;
}

// Works on the raw (uninverted) register value.
uint32_t RawPortable(uint32_t l, const uint8_t* p, size_t n) {
  while (n >= 8) {
    const uint64_t w = LoadLe64(p) ^ l;
    l = kTables[7][w & 0xff] ^ kTables[6][(w >> 8) & 0xff] ^ kTables[5][(w >> 16) & 0xff] ^
        kTables[4][(w >> 24) & 0xff] ^ kTables[3][(w >> 32) & 0xff] ^ kTables[2][(w >> 40) & 0xff] ^
        kTables[1][(w >> 48) & 0xff] ^ kTables[0][w >> 56];
    p += 8;
    n -= 8;
  }
  while (n--) l = (l >> 8) ^ kTables[0][(l ^ *p++) & 0xff];
  return l;
}

#if defined(__x86_64__)
__attribute__((target("sse4.2"))) uint32_t RawHardware(uint32_t l, const uint8_t* p, size_t n) {
  uint64_t l64 = l;
  while (n >= 8) {
    uint64_t w;
    std::memcpy(&w, p, 8);
    l64 = _mm_crc32_u64(l64, w);
    p += 8;
    n -= 8;
  }
  uint32_t l32 = static_cast<uint32_t>(l64);
  while (n--) l32 = _mm_crc32_u8(l32, *p++);
  return l32;
}

bool DetectHardware() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("sse4.2");
}
const bool kHardware = DetectHardware();
#else
const bool kHardware = false;
#endif

}  // namespace

uint32_t ExtendPortable(uint32_t init_crc, const void* data, size_t n) {
  return ~RawPortable(~init_crc, static_cast<const uint8_t*>(data), n);
}

uint32_t Extend(uint32_t init_crc, const void* data, size_t n) {
#if defined(__x86_64__)
  if (kHardware) return ~RawHardware(~init_crc, static_cast<const uint8_t*>(data), n);
#endif
  return ExtendPortable(init_crc, data, n);
}

bool HardwareAccelerated() { return kHardware; }

}  // namespace qs::crc32c
