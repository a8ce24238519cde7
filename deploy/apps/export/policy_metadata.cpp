#include "deploy/apps/export/policy_metadata.h"

#include <cstdio>
#include <sstream>

#include "actor/env/observation.h"
#include "common/config/text_config.h"
#include "deploy/apps/export/policy_onnx.h"

namespace qs::exporter {
namespace {

std::string Fixed(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string Join(const std::vector<std::string>& parts) {
  std::string s;
  for (const auto& p : parts) s += (s.empty() ? "" : ",") + p;
  return s;
}

}  // namespace

std::string ImageInputName(int image) {
  static const char* const kNames[ObservationInputs::kImages] = {"depth", "local_map", "global_map"};
  return kNames[image];
}

std::vector<std::string> PolicyInputNames(const nn::PolicyNetConfig& cfg) {
  std::vector<std::string> names;
  for (int k = 0; k < ObservationInputs::kImages; ++k)
    if (cfg.inputs.image[k]) names.push_back(ImageInputName(k));
  if (cfg.inputs.action_vector) names.push_back("action_vector");
  names.push_back("h");
  names.push_back("c");
  return names;
}

std::vector<std::pair<std::string, std::string>> PolicyMetadata(const nn::PolicyNet& net,
                                                                 const PolicyOnnxOptions& options) {
  const nn::PolicyNetConfig& cfg = net.config();
  const EnvConfig& env = options.env;
  const int64_t S = cfg.image_size, H = cfg.lstm_hidden;
  char hash[32];
  std::snprintf(hash, sizeof hash, "0x%016llx", static_cast<unsigned long long>(net.layout().Hash()));
  std::string actions;
  for (int a = 0; a < cfg.n_actions; ++a) {
    if (a) actions += ',';
    actions += std::to_string(a) + " " + std::string(ActionName(a));
  }
  const std::string image = "uint8 [1,1," + std::to_string(S) + "," + std::to_string(S) +
                            "], row-major, row 0 the top of the image: the observation's bytes as they are "
                            "(the model casts them to float and multiplies by 1/255)";
  std::vector<std::pair<std::string, std::string>> m = {
      {kFormatKey, kFormat},
      {"quadsearch.layout_hash", hash},
      {"quadsearch.weights_version", std::to_string(options.weights_version)},
      {"quadsearch.weights_precision",
       options.precision == Precision::kFixed16
           ? "fixed16: Gemm weights as 16-bit fixed point per output row (two int8 planes and a scale), "
             "convolutions and biases fp32; computed in fp32"
           : "fp32"},
      {"quadsearch.network", ToTextConfig(options.network)},
      {"quadsearch.inputs", Join(PolicyInputNames(cfg))},
      {"quadsearch.outputs", kOutputNames},
      {"quadsearch.image_size", std::to_string(S)},
      {"quadsearch.image_encoding", image},
      {"quadsearch.depth",
       "z-depth along the optical axis, rendered " + std::to_string(env.camera().width()) + "x" +
           std::to_string(env.camera().height()) + " (" + Fixed(env.camera().fov_deg()) + " deg horizontal, pitched " +
           Fixed(env.camera().pitch_deg()) + " deg down) and average-pooled " + std::to_string(env.camera().pool()) +
           "x" + std::to_string(env.camera().pool()) + "; 0..255 = 0.." + Fixed(env.camera().depth_max()) +
           " m, saturating"},
      {"quadsearch.local_map", "target-belief entropy 0..1 bit as 0..255, egocentric (heading up), " +
                                   Fixed(env.maps().local_extent()) + " m across"},
      {"quadsearch.global_map",
       "target-belief entropy 0..1 bit as 0..255, egocentric (heading up), the whole floor in view at any pose"},
      {"quadsearch.action_vector",
       "float32 [1," + std::to_string(cfg.action_vector_size) + "]: [0," + std::to_string(kNumActions) +
           ") one-hot previous action, " + std::to_string(kStartToken) + " start token (1 before the first action), " +
           std::to_string(kPrevValid) + " previous action was valid (1 at the start), " +
           std::to_string(kTimeRemaining) + " time remaining (T - t) / T, T = " + std::to_string(env.max_steps())},
      {"quadsearch.action_vector_size", std::to_string(cfg.action_vector_size)},
      {"quadsearch.n_actions", std::to_string(cfg.n_actions)},
      {"quadsearch.actions", actions},
      {"quadsearch.action_steps", "forward " + Fixed(env.drone().forward_step()) + " m, up/down " +
                                      Fixed(env.drone().vertical_step()) + " m, yaw " +
                                      Fixed(env.drone().yaw_step_deg()) + " deg"},
      {"quadsearch.state_size", std::to_string(cfg.state_size())},
      {"quadsearch.state",
       "h, c float32 [1," + std::to_string(cfg.state_size()) + "]" +
           (cfg.critic_lstm ? " = [actor LSTM " + std::to_string(H) + ", critic LSTM " + std::to_string(H) + "]" : "") +
           "; zeros at the start of an episode, then each step's h_out, c_out"},
      {"quadsearch.policy", "logits [1," + std::to_string(cfg.n_actions) +
                                "] of a categorical policy: act with the argmax or a sample of softmax(logits); "
                                "value [1,1] is the critic's estimate of the return"},
  };
  if (!cfg.inputs.action_vector)
    m.push_back({"quadsearch.note", "this network does not read the action vector (an ablation)"});
  return m;
}

}  // namespace qs::exporter
