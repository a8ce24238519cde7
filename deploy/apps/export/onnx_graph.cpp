#include "deploy/apps/export/onnx_graph.h"

namespace qs::exporter {

void OnnxGraph::SetShape(onnx::ValueInfoProto* info, const std::string& name, const std::vector<int64_t>& shape,
                         int elem_type) {
  info->set_name(name);
  auto* t = info->mutable_type()->mutable_tensor_type();
  t->set_elem_type(elem_type);
  for (int64_t d : shape) t->mutable_shape()->add_dim()->set_dim_value(d);
}

void OnnxGraph::AddInput(const std::string& name, const std::vector<int64_t>& shape, int elem_type) {
  SetShape(graph_->add_input(), name, shape, elem_type);
}

void OnnxGraph::AddOutput(const std::string& name, const std::vector<int64_t>& shape) {
  SetShape(graph_->add_output(), name, shape, onnx::TensorProto::FLOAT);
}

std::string OnnxGraph::Constant(const std::string& name, const std::vector<int64_t>& shape,
                                const std::vector<float>& values) {
  onnx::TensorProto* t = graph_->add_initializer();
  t->set_name(name);
  t->set_data_type(onnx::TensorProto::FLOAT);
  for (int64_t d : shape) t->add_dims(d);
  // raw_data is little-endian, which is what this (x86-64, arm64) host holds in memory.
  t->set_raw_data(std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float)));
  return name;
}

std::string OnnxGraph::Int8Constant(const std::string& name, const std::vector<int64_t>& shape,
                                    const std::vector<int8_t>& values) {
  onnx::TensorProto* t = graph_->add_initializer();
  const std::string stored = name + ".int8";
  t->set_name(stored);
  t->set_data_type(onnx::TensorProto::INT8);
  for (int64_t d : shape) t->add_dims(d);
  t->set_raw_data(std::string(reinterpret_cast<const char*>(values.data()), values.size()));
  onnx::NodeProto* cast = Node("Cast", name + ".cast", {stored}, {name});
  SetInt(cast, "to", onnx::TensorProto::FLOAT);
  return name;
}

onnx::NodeProto* OnnxGraph::Node(const std::string& op, const std::string& name, const std::vector<std::string>& inputs,
                                 std::vector<std::string> outputs) {
  onnx::NodeProto* n = graph_->add_node();
  n->set_op_type(op);
  n->set_name(name);
  for (const auto& in : inputs) n->add_input(in);
  if (outputs.empty()) outputs.push_back(name);
  for (const auto& out : outputs) n->add_output(out);
  return n;
}

void OnnxGraph::SetInts(onnx::NodeProto* node, const std::string& attr, const std::vector<int64_t>& values) {
  onnx::AttributeProto* a = node->add_attribute();
  a->set_name(attr);
  a->set_type(onnx::AttributeProto::INTS);
  for (int64_t v : values) a->add_ints(v);
}

void OnnxGraph::SetInt(onnx::NodeProto* node, const std::string& attr, int64_t value) {
  onnx::AttributeProto* a = node->add_attribute();
  a->set_name(attr);
  a->set_type(onnx::AttributeProto::INT);
  a->set_i(value);
}

}  // namespace qs::exporter
