#include "deploy/apps/export/opencv_policy.h"

#include <opencv2/dnn.hpp>
#include <stdexcept>

#include "deploy/apps/export/policy_metadata.h"

namespace qs::exporter {

struct OpenCvPolicy::Impl {
  cv::dnn::Net net;
  std::vector<cv::Mat> images;  // [1, 1, S, S] uint8 per image read
  cv::Mat action_vector, h, c;  // [1, V], [1, state]
  std::vector<cv::Mat> out;
  std::vector<cv::String> out_names{"logits", "value", "h_out", "c_out"};
};

OpenCvPolicy::OpenCvPolicy(const std::string& onnx_path, const nn::PolicyNetConfig& cfg)
    : impl_(std::make_unique<Impl>()), cfg_(cfg), h_(cfg.state_size(), 0.0f), c_(cfg.state_size(), 0.0f) {
  try {
    impl_->net = cv::dnn::readNetFromONNX(onnx_path);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(onnx_path + ": OpenCV dnn cannot load it: " + e.err);
  }
  impl_->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  impl_->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  const int S = static_cast<int>(cfg.image_size), shape[] = {1, 1, S, S};
  for (int k = 0; k < cfg.inputs.channels(); ++k) impl_->images.emplace_back(4, shape, CV_8U);
  impl_->action_vector = cv::Mat(1, static_cast<int>(cfg.action_vector_size), CV_32F);
  impl_->h = cv::Mat(1, static_cast<int>(cfg.state_size()), CV_32F);
  impl_->c = cv::Mat(1, static_cast<int>(cfg.state_size()), CV_32F);
}

OpenCvPolicy::~OpenCvPolicy() = default;

void OpenCvPolicy::Step(bool episode_start, const uint8_t* planes, const float* action_vector, float* logits,
                        float* value) {
  Impl& m = *impl_;
  if (episode_start) {
    std::fill(h_.begin(), h_.end(), 0.0f);
    std::fill(c_.begin(), c_.end(), 0.0f);
  }
  const int64_t plane = cfg_.image_size * cfg_.image_size;
  int j = 0;
  for (int k = 0; k < nn::PolicyNetConfig::kImages; ++k) {
    if (!cfg_.inputs.image[k]) continue;
    std::copy(planes + j * plane, planes + (j + 1) * plane, m.images[j].ptr<uint8_t>());
    m.net.setInput(m.images[j], ImageInputName(k));
    ++j;
  }
  if (cfg_.inputs.action_vector) {
    std::copy(action_vector, action_vector + cfg_.action_vector_size, m.action_vector.ptr<float>());
    m.net.setInput(m.action_vector, "action_vector");
  }
  std::copy(h_.begin(), h_.end(), m.h.ptr<float>());
  std::copy(c_.begin(), c_.end(), m.c.ptr<float>());
  m.net.setInput(m.h, "h");
  m.net.setInput(m.c, "c");
  m.net.forward(m.out, m.out_names);
  const float* l = m.out[0].ptr<float>();
  std::copy(l, l + cfg_.n_actions, logits);
  *value = m.out[1].ptr<float>()[0];
  const float* h = m.out[2].ptr<float>();
  const float* c = m.out[3].ptr<float>();
  std::copy(h, h + h_.size(), h_.begin());
  std::copy(c, c + c_.size(), c_.begin());
}

}  // namespace qs::exporter
