// What the export tests share: a reduced network whose policy is not uniform, and the check of
// an exported model in OpenCV's dnn against PolicyNet::Act over a reference run.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "common/nn/policy_net.h"
#include "deploy/apps/export/opencv_policy.h"
#include "deploy/apps/export/reference_episode.h"

namespace qs::exporter::check {

// Small widths (fast) at the observation's real size, 84, so SearchEnv can feed it.
inline NetworkConfig ReducedNetwork() {
  NetworkConfig n;
  n.set_conv1_channels(4);
  n.set_conv2_channels(8);
  n.set_conv3_channels(8);
  n.set_encoder_features(16);
  n.set_action_features(8);
  n.set_lstm_hidden(16);
  n.set_head_hidden(8);
  return n;
}

// An initialised network's policy output is scaled by 0.01 (near-uniform logits, many near
// ties); a trained one's is not. Scale it up so that argmax comparisons mean something.
inline void SharpenPolicy(nn::PolicyNet* net) {
  const nn::ParamTensor& t = net->layout().Find("actor.out.weight");
  for (int64_t i = t.offset; i < t.offset + t.size(); ++i) net->params()[i] *= 200.0f;
}

// max |a - b| / max(max |b|, floor): the error relative to the reference's scale.
inline double ScaledError(const std::vector<float>& a, const std::vector<float>& b, double floor) {
  double err = 0, scale = floor;
  for (size_t i = 0; i < b.size(); ++i) {
    err = std::max(err, std::abs(static_cast<double>(a[i]) - b[i]));
    scale = std::max(scale, std::abs(static_cast<double>(b[i])));
  }
  return err / scale;
}

struct Agreement {
  int steps = 0, same_action = 0;
  double logit_error = 0, value_error = 0;  // largest over the steps (scaled)
};

// Runs the ONNX file in OpenCV over the reference steps, carrying h and c, and compares each
// step's logits (scaled by the step's largest logit) and value (relative, floor 1) with what
// PolicyNet::Act computed.
inline Agreement CompareWithOpenCv(const std::string& onnx, const nn::PolicyNetConfig& cfg,
                                   const std::vector<ReferenceStep>& ref) {
  OpenCvPolicy policy(onnx, cfg);
  Agreement a;
  std::vector<float> logits(static_cast<size_t>(cfg.n_actions));
  for (const ReferenceStep& r : ref) {
    float value = 0;
    policy.Step(r.episode_start, r.planes.data(), r.action_vector.data(), logits.data(), &value);
    const int action = static_cast<int>(std::max_element(logits.begin(), logits.end()) - logits.begin());
    ++a.steps;
    a.same_action += action == r.action;
    a.logit_error = std::max(a.logit_error, ScaledError(logits, r.logits, 1e-6));
    a.value_error = std::max(a.value_error, ScaledError({value}, {r.value}, 1.0));
  }
  return a;
}

}  // namespace qs::exporter::check
