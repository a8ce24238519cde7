// PolicyWeights messages (proto/weights.proto) to and from a parameter buffer.
//
// A message carries the layout (names, shapes, offsets) and its hash beside the values, so a
// receiver can tell weights for another network apart from corrupt ones and say which tensor
// differs. Loading checks, in order: layout hash, every tensor's name/shape/offset, the number of
// values, and that every value is finite; each failure is a LayoutError with a message naming the
// first mismatch. Nothing is written to the destination unless every check passed.
#pragma once

#include <cstdint>
#include <string>

#include "common/nn/param_layout.h"
#include "common/nn/policy_net.h"
#include "proto/weights.pb.h"

namespace qs::nn {

PolicyWeights ToWeightsProto(const ParamLayout& layout, const float* params, uint64_t version);
inline PolicyWeights ToWeightsProto(const PolicyNet& net, uint64_t version) {
  return ToWeightsProto(net.layout(), net.params(), version);
}

// Copies msg's parameters into params [layout.size()], from fp32 `parameters` or from
// `parameters_fp16` (the shipped form, qs-export weights --fp16); a message with both, or with a
// byte count that is not a whole number of fp16 values, is a LayoutError. Returns msg.version().
uint64_t LoadWeightsProto(const PolicyWeights& msg, const ParamLayout& layout, float* params);
inline uint64_t LoadWeightsProto(const PolicyWeights& msg, PolicyNet* net) {
  return LoadWeightsProto(msg, net->layout(), net->params());
}

// The same weights with their fp32 `parameters` rounded to IEEE half precision (to nearest, ties
// to even) in `parameters_fp16`, little-endian: half the bytes, for the policies models/ ships
// (16 MB per folder). LayoutError if msg holds fp16 already, or a value beyond fp16's range
// (|x| > 65504, which would become an infinity) or not finite, naming the parameter.
PolicyWeights ToFp16Weights(const PolicyWeights& msg);

// Files hold one serialised PolicyWeights. Saving writes path + ".tmp" and renames it over path,
// so a reader sees the old file or the new one, never half of one. IoError if it cannot.
void SaveWeightsFile(const std::string& path, const PolicyWeights& msg);
// IoError if the file cannot be read or does not parse.
PolicyWeights LoadWeightsFile(const std::string& path);

}  // namespace qs::nn
