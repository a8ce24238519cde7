// A small builder over onnx::GraphProto (Debian's libonnx-dev protobuf classes): named float
// inputs and outputs of fixed shape, initializers, and nodes of the elementary operators
// qs-export writes. It knows nothing of the policy; deploy/apps/export/policy_onnx.cpp composes it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "onnx/onnx_pb.h"  // onnx-ml.pb.h, with the ONNX_API it needs

namespace qs::exporter {

class OnnxGraph {
 public:
  explicit OnnxGraph(onnx::GraphProto* graph) : graph_(graph) {}

  // A graph input of `elem_type` (onnx::TensorProto::FLOAT, UINT8, ...).
  void AddInput(const std::string& name, const std::vector<int64_t>& shape, int elem_type = onnx::TensorProto::FLOAT);
  void AddOutput(const std::string& name, const std::vector<int64_t>& shape);

  // An fp32 initializer (biases, constants); returns its name.
  std::string Constant(const std::string& name, const std::vector<int64_t>& shape, const std::vector<float>& values);
  // An INT8 initializer `name`.int8 behind a Cast to float; returns the name of the float
  // tensor (`name`), which runtimes fold into a constant when they load the model.
  std::string Int8Constant(const std::string& name, const std::vector<int64_t>& shape,
                           const std::vector<int8_t>& values);

  // One node; returns its first output. `outputs` empty: one output named after the node.
  onnx::NodeProto* Node(const std::string& op, const std::string& name, const std::vector<std::string>& inputs,
                        std::vector<std::string> outputs = {});
  std::string Op(const std::string& op, const std::string& name, const std::vector<std::string>& inputs) {
    return Node(op, name, inputs)->output(0);
  }

  static void SetInts(onnx::NodeProto* node, const std::string& attr, const std::vector<int64_t>& values);
  static void SetInt(onnx::NodeProto* node, const std::string& attr, int64_t value);

 private:
  static void SetShape(onnx::ValueInfoProto* info, const std::string& name, const std::vector<int64_t>& shape,
                       int elem_type);
  onnx::GraphProto* graph_;
};

}  // namespace qs::exporter
