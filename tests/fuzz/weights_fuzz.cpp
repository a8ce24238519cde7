// Weights from the network (qs/weights) or a file (checkpoints/weights.pb), loaded against a
// layout: LoadWeightsProto must refuse anything that does not match, without writing, and never
// read or write outside the parameter buffer.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "common/nn/param_layout.h"
#include "common/nn/weights_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const qs::nn::ParamLayout* layout = [] {
    auto* l = new qs::nn::ParamLayout;
    l->Add("conv.weight", {2, 3, 3, 1});
    l->Add("conv.bias", {2});
    l->Add("fc.weight", {4, 8});
    return l;
  }();
  qs::PolicyWeights msg;
  if (!msg.ParseFromArray(data, static_cast<int>(size))) return 0;
  std::vector<float> params(static_cast<size_t>(layout->size()), 0.5f);
  try {
    qs::nn::LoadWeightsProto(msg, *layout, params.data());
  } catch (const std::exception&) {
    for (float p : params) {
      if (p != 0.5f) __builtin_trap();  // a refused message changed the parameters
    }
  }
  return 0;
}
