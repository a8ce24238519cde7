// What an exported policy's ONNX file says about itself (ModelProto.metadata_props), so that a
// program on the robot can check that it feeds the model what it was trained on: the layout
// hash of the weights, the observation specification (sizes, value scaling, plane order) and
// the meaning of each action. Every key starts with "quadsearch."; docs/deployment.md lists them.
// deploy/examples/onboard_policy.cpp reads them without this header (it links only OpenCV), and
// the export tests check the two agree.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "common/nn/policy_net.h"

namespace qs::exporter {

struct PolicyOnnxOptions;

// The kind and version of the model's interface: a change of inputs, outputs or their meaning
// changes it, so that an onboard program refuses a model it does not know how to feed.
inline constexpr const char* kFormatKey = "quadsearch.format";
inline constexpr const char* kFormat = "quadsearch-policy-step-1";

// The graph's input names, in the order of the graph (only those the network reads).
std::vector<std::string> PolicyInputNames(const nn::PolicyNetConfig& cfg);
inline constexpr const char* kOutputNames = "logits,value,h_out,c_out";
std::string ImageInputName(int image);  // "depth", "local_map", "global_map"

// (key, value) pairs in a fixed order.
std::vector<std::pair<std::string, std::string>> PolicyMetadata(const nn::PolicyNet& net,
                                                                 const PolicyOnnxOptions& options);

}  // namespace qs::exporter
