#include "common/transport/envelope_cdr.h"

#include <algorithm>

namespace qs {
namespace {

// A cursor over the body (the bytes after the 4-byte header, where CDR alignment counts from).
struct Cursor {
  const uint8_t* body;
  size_t end;
  size_t pos = 0;
  bool little;

  bool Align(size_t a) {
    pos = (pos + a - 1) / a * a;
    return pos <= end;
  }
  bool U32(uint32_t* v) {
    if (!Align(4) || end - pos < 4) return false;
    const uint8_t* p = body + pos;
    *v = little ? (uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24)
                : (uint32_t(p[3]) | uint32_t(p[2]) << 8 | uint32_t(p[1]) << 16 | uint32_t(p[0]) << 24);
    pos += 4;
    return true;
  }
  bool U64(uint64_t* v) {
    if (end - pos < 8) return false;
    const uint8_t* p = body + pos;
    uint64_t x = 0;
    for (int i = 0; i < 8; ++i) x |= uint64_t(p[little ? i : 7 - i]) << (8 * i);
    *v = x;
    pos += 8;
    return true;
  }
};

}  // namespace

bool ParseEnvelopeCdr(const uint8_t* data, size_t size, EnvelopeView* view) {
  if (size < 4 || data[0] != 0) return false;
  const uint8_t kind = data[1];  // 0 CDR_BE, 1 CDR_LE, 6 CDR2_BE, 7 CDR2_LE
  if (kind != 0 && kind != 1 && kind != 6 && kind != 7) return false;
  Cursor c{data + 4, size - 4, 0, (kind & 1) != 0};
  const size_t max_align = kind >= 6 ? 4 : 8;
  uint32_t source_len = 0, payload_len = 0;
  uint64_t sequence = 0;
  if (!c.U32(&source_len) || source_len == 0 || source_len > c.end - c.pos) return false;
  const char* source = reinterpret_cast<const char*>(c.body + c.pos);
  c.pos += source_len;
  if (!c.Align(std::min<size_t>(8, max_align)) || !c.U64(&sequence) || !c.U32(&payload_len)) return false;
  if (payload_len > c.end - c.pos) return false;
  *view = EnvelopeView{std::string_view(source, source_len - 1), sequence, c.body + c.pos, payload_len};
  return true;
}

}  // namespace qs
