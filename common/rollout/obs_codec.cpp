#include "common/rollout/obs_codec.h"

#include <zstd.h>
#include <zstd_errors.h>

#include <cstring>
#include <memory>
#include <stdexcept>

namespace qs {
namespace {

// One compression and one decompression context per thread, reused: creating them costs more
// than compressing a chunk.
struct CCtxFree {
  void operator()(ZSTD_CCtx* c) const { ZSTD_freeCCtx(c); }
};
struct DCtxFree {
  void operator()(ZSTD_DCtx* d) const { ZSTD_freeDCtx(d); }
};

ZSTD_CCtx* ThreadCCtx() {
  thread_local std::unique_ptr<ZSTD_CCtx, CCtxFree> ctx(ZSTD_createCCtx());
  return ctx.get();
}
ZSTD_DCtx* ThreadDCtx() {
  thread_local std::unique_ptr<ZSTD_DCtx, DCtxFree> ctx(ZSTD_createDCtx());
  return ctx.get();
}

}  // namespace

ObsEncoding ObsEncodingOf(const TransportConfig& cfg) {
  ObsEncoding e;
  e.codec = cfg.obs_codec() == "zstd" ? OBS_ZSTD : OBS_RAW;
  e.level = cfg.zstd_level();
  return e;
}

void EncodeObservations(const uint8_t* data, size_t n, const ObsEncoding& encoding, std::string* out) {
  if (encoding.codec == OBS_RAW) {
    out->assign(reinterpret_cast<const char*>(data), n);
    return;
  }
  out->resize(ZSTD_compressBound(n));
  // ZSTD_compressCCtx writes the content size into the frame header (what CheckPayloadClaim reads).
  const size_t written = ZSTD_compressCCtx(ThreadCCtx(), out->data(), out->size(), data, n, encoding.level);
  if (ZSTD_isError(written)) throw std::runtime_error(std::string("zstd compression failed: ") + ZSTD_getErrorName(written));
  out->resize(written);
}

PayloadProblem CheckPayloadClaim(ObsCodec codec, const std::string& payload, size_t expected) {
  if (codec == OBS_RAW) return payload.size() == expected ? PayloadProblem::kNone : PayloadProblem::kSize;
  // The sum of the content sizes in every frame's header (zstd's stable API: one frame at a time;
  // the headers and block headers are read, nothing is decoded).
  const char* p = payload.data();
  size_t left = payload.size();
  unsigned long long claim = 0;
  if (left == 0) return PayloadProblem::kCorrupt;
  while (left > 0) {
    const unsigned long long frame_content = ZSTD_getFrameContentSize(p, left);
    if (frame_content == ZSTD_CONTENTSIZE_ERROR) return PayloadProblem::kCorrupt;
    if (frame_content == ZSTD_CONTENTSIZE_UNKNOWN) return PayloadProblem::kSize;
    if (frame_content > expected - claim) return PayloadProblem::kClaim;  // claim <= expected here: no overflow
    claim += frame_content;
    const size_t frame_bytes = ZSTD_findFrameCompressedSize(p, left);
    if (ZSTD_isError(frame_bytes)) return PayloadProblem::kCorrupt;
    p += frame_bytes;
    left -= frame_bytes;
  }
  return claim == expected ? PayloadProblem::kNone : PayloadProblem::kSize;
}

PayloadProblem DecodeObservations(ObsCodec codec, const std::string& payload, uint8_t* dst, size_t expected) {
  if (codec == OBS_RAW) {
    if (payload.size() != expected) return PayloadProblem::kSize;
    std::memcpy(dst, payload.data(), expected);
    return PayloadProblem::kNone;
  }
  // zstd checks every frame's content against its header, and stops at the destination's end.
  const size_t got = ZSTD_decompressDCtx(ThreadDCtx(), dst, expected, payload.data(), payload.size());
  if (ZSTD_isError(got)) {
    return ZSTD_getErrorCode(got) == ZSTD_error_dstSize_tooSmall ? PayloadProblem::kClaim : PayloadProblem::kCorrupt;
  }
  return got == expected ? PayloadProblem::kNone : PayloadProblem::kSize;
}

}  // namespace qs
