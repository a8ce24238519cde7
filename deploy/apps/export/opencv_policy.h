// An exported policy (deploy/apps/export/policy_onnx.h) stepped by OpenCV's dnn module, the second
// runtime the export is checked with (tests/deploy/apps/export) and timed against (qs-bench onnx).
// It carries h and c between steps and zeroes them at an episode's start, as a robot would.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/nn/network_config.h"

namespace qs::exporter {

class OpenCvPolicy {
 public:
  // Loads the ONNX file with cv::dnn::readNetFromONNX (CPU, OpenCV's own backend). cfg says which
  // inputs the model has. std::runtime_error with OpenCV's message if it does not load.
  OpenCvPolicy(const std::string& onnx_path, const nn::PolicyNetConfig& cfg);
  ~OpenCvPolicy();
  OpenCvPolicy(const OpenCvPolicy&) = delete;
  OpenCvPolicy& operator=(const OpenCvPolicy&) = delete;

  // One env step. planes [C, S, S]: the images the network reads, in image order, as uint8
  // bytes; action_vector [V] (ignored if the network does not read it). Writes logits [A] and
  // the value; the state moves on.
  void Step(bool episode_start, const uint8_t* planes, const float* action_vector, float* logits, float* value);

  const std::vector<float>& h() const { return h_; }
  const std::vector<float>& c() const { return c_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  nn::PolicyNetConfig cfg_;
  std::vector<float> h_, c_;
};

}  // namespace qs::exporter
