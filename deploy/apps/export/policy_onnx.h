// A trained PolicyNet as an ONNX model of one env step (docs/deployment.md):
//
//   inputs   depth, local_map, global_map  uint8 [1, 1, S, S]  the observation's bytes as they are
//                                          (the model casts and multiplies by 1/255 itself)
//            action_vector                 float32 [1, V]
//            h, c                          float32 [1, state_size]  zeros at an episode's start
//   outputs  logits [1, A], value [1, 1], h_out, c_out [1, state_size]  (feed back as h, c)
//
// Only the inputs the network reads are in the graph (the observation switches of the
// ablations). The LSTM step is written out of Gemm, Add, Split, Sigmoid, Tanh and Mul, because
// OpenCV 4.6's dnn cannot load an LSTM node whose initial state is a graph input (opencv#21118).
// Opset 11, batch 1, fixed shapes, float32 but for the images. Metadata: deploy/apps/export/policy_metadata.h.
//
// Precision: every Gemm weight is stored either as fp32 or as 16-bit fixed point per output row
// (deploy/apps/export/fixed16.h: half the bytes, loadable by OpenCV 4.6, which refuses fp16
// initializers); convolution weights and biases are fp32 always. Computation is fp32 either way,
// and a runtime that folds constants (OpenCV, onnxruntime) runs both at the same speed.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "common/nn/policy_net.h"
#include "deploy/apps/export/fixed16.h"
#include "deploy/apps/export/onnx_graph.h"
#include "onnx/onnx_pb.h"  // onnx-ml.pb.h, with the ONNX_API it needs
#include "proto/env_config.pb.h"
#include "proto/network_config.pb.h"

namespace qs::exporter {

inline constexpr int64_t kOnnxOpset = 11;

enum class Precision { kFp32, kFixed16 };
// "fixed16" | "fp32", as --precision takes them; ConfigError naming `flag` otherwise.
Precision ParsePrecision(const std::string& flag, const std::string& name);
const char* PrecisionName(Precision precision);

// A model that fails the ONNX checker or shape inference.
class ExportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PolicyOnnxOptions {
  // The run config's sections the model's metadata describes; network must be the one `net` was
  // built from (FromProto(network) == net.config()).
  NetworkConfig network;
  EnvConfig env;
  Precision precision = Precision::kFixed16;  // of the Gemm weights
  uint64_t weights_version = 0;
};

// The whole network as one ONNX model, with its metadata.
onnx::ModelProto PolicyToOnnx(const nn::PolicyNet& net, const PolicyOnnxOptions& options);

// onnx::checker::check_model, then strict shape inference, whose inferred output shapes must be
// the declared ones. ExportError with the checker's message otherwise.
void CheckOnnxModel(const onnx::ModelProto& model);

// Serialises model to path atomically (temporary name, rename). IoError naming the path if it
// cannot be written.
void WriteOnnxFile(const std::string& path, const onnx::ModelProto& model);

// Rounds, in place, the parameters the model stores at `precision` (at kFixed16 every weight of
// rank 2) as the model stores them, so that a PolicyNet with them computes the exported function.
void RoundAsExported(const nn::ParamLayout& layout, Precision precision, float* params);
bool StoredAsFixed16(const nn::ParamTensor& tensor, Precision precision);

}  // namespace qs::exporter
