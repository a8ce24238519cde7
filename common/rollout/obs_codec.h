// The observation payload of a RolloutChunk (RolloutChunk.obs_codec): the raw planes, or zstd
// frames of them (docs/transport.md, "Compressed observations").
//
// The actor encodes a chunk's planes once. The learner first checks what the payload claims
// against the size the run's shape declares (CheckPayloadClaim, no decoding), then decodes
// straight into its batch row (DecodeObservations), never past that size. Nothing is ever
// allocated from a size that a chunk claims. The rollout store keeps chunks as received, so replay
// decodes the same way.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "proto/transport_config.pb.h"
#include "proto/rollout.pb.h"

namespace qs {

// How an actor encodes observations: from the run's transport config (obs_codec, zstd_level).
struct ObsEncoding {
  ObsCodec codec = OBS_RAW;
  int level = 1;
};
ObsEncoding ObsEncodingOf(const TransportConfig& cfg);

// Why a payload was refused (each counted under its own reason in DroppedChunks).
enum class PayloadProblem {
  kNone,
  kCorrupt,  // not zstd, or a frame fails to decode
  kSize,     // decodes (or says it decodes) to fewer bytes than expected, or does not say
  kClaim,    // claims more bytes than expected
};

// Encodes data [n] into *out (zstd: one frame, content size in its header).
void EncodeObservations(const uint8_t* data, size_t n, const ObsEncoding& encoding, std::string* out);

// What the payload says about its decoded size, against `expected` bytes, without decoding.
PayloadProblem CheckPayloadClaim(ObsCodec codec, const std::string& payload, size_t expected);

// Decodes the payload into dst [expected]; writes at most `expected` bytes whatever it holds.
PayloadProblem DecodeObservations(ObsCodec codec, const std::string& payload, uint8_t* dst, size_t expected);

}  // namespace qs
