#include "common/nn/weights_io.h"

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "common/error.h"

namespace qs::nn {

PolicyWeights ToWeightsProto(const ParamLayout& layout, const float* params, uint64_t version) {
  PolicyWeights msg;
  msg.set_version(version);
  msg.set_layout_hash(layout.Hash());
  for (const ParamTensor& t : layout.tensors()) {
    TensorLayout* tl = msg.add_layout();
    tl->set_name(t.name);
    for (int64_t d : t.shape) tl->add_shape(d);
    tl->set_offset(t.offset);
  }
  msg.mutable_parameters()->Add(params, params + layout.size());
  return msg;
}

uint64_t LoadWeightsProto(const PolicyWeights& msg, const ParamLayout& layout, float* params) {
  std::ostringstream err;
  if (msg.layout_hash() != layout.Hash()) {
    err << "weights have layout hash " << std::hex << msg.layout_hash() << ", this network's is " << layout.Hash()
        << std::dec << ": ";
    // Name the first difference, which is what a person needs to see.
    const auto& ts = layout.tensors();
    const int n = std::min<int>(msg.layout_size(), static_cast<int>(ts.size()));
    bool found = false;
    for (int i = 0; i < n && !found; ++i) {
      const TensorLayout& m = msg.layout(i);
      Shape ms(m.shape().begin(), m.shape().end());
      if (m.name() != ts[i].name || ms != ts[i].shape) {
        err << "tensor " << i << " is " << m.name() << ' ' << ShapeString(ms) << " in the weights but "
            << ts[i].name << ' ' << ShapeString(ts[i].shape) << " here";
        found = true;
      }
    }
    if (!found) err << msg.layout_size() << " tensors in the weights, " << ts.size() << " here";
    throw LayoutError(err.str());
  }
  const auto& ts = layout.tensors();
  if (msg.layout_size() != static_cast<int>(ts.size()))
    throw LayoutError("weights list " + std::to_string(msg.layout_size()) + " tensors, the layout has " +
                      std::to_string(ts.size()));
  for (size_t i = 0; i < ts.size(); ++i) {
    const TensorLayout& m = msg.layout(static_cast<int>(i));
    const Shape ms(m.shape().begin(), m.shape().end());
    if (m.name() != ts[i].name || ms != ts[i].shape || m.offset() != ts[i].offset)
      throw LayoutError("weights tensor " + std::to_string(i) + " (" + m.name() + ' ' + ShapeString(ms) + " @" +
                        std::to_string(m.offset()) + ") does not match " + ts[i].name + ' ' +
                        ShapeString(ts[i].shape) + " @" + std::to_string(ts[i].offset));
  }
  const bool fp16 = msg.has_parameters_fp16();
  if (fp16 && msg.parameters_size() > 0)
    throw LayoutError("weights hold both fp32 parameters and parameters_fp16; a weights file has one or the other");
  if (fp16 && msg.parameters_fp16().size() % 2 != 0)
    throw LayoutError("weights parameters_fp16 hold " + std::to_string(msg.parameters_fp16().size()) +
                      " bytes, not a whole number of fp16 values");
  const int64_t n = fp16 ? static_cast<int64_t>(msg.parameters_fp16().size() / 2) : msg.parameters_size();
  if (n != layout.size())
    throw LayoutError("weights hold " + std::to_string(n) + (fp16 ? " fp16" : "") + " values, the layout needs " +
                      std::to_string(layout.size()));
  // fp32 values are read where they lie; fp16 ones are decoded once, into a scratch buffer, so
  // that nothing reaches params before every value was checked.
  std::vector<float> decoded;
  const float* values = msg.parameters().data();
  if (fp16) {
    decoded.resize(static_cast<size_t>(n));
    const auto* bytes = reinterpret_cast<const unsigned char*>(msg.parameters_fp16().data());
    for (int64_t i = 0; i < n; ++i) {
      const auto bits = static_cast<uint16_t>(bytes[2 * i] | (bytes[2 * i + 1] << 8));  // little-endian
      decoded[static_cast<size_t>(i)] = static_cast<float>(Eigen::half(Eigen::half_impl::raw_uint16_to_half(bits)));
    }
    values = decoded.data();
  }
  for (int64_t i = 0; i < n; ++i)
    if (!std::isfinite(values[i]))
      throw LayoutError("weights value " + std::to_string(i) + " (in " + layout.TensorAt(i).name + ") is not finite");
  std::copy(values, values + n, params);
  return msg.version();
}

PolicyWeights ToFp16Weights(const PolicyWeights& msg) {
  if (msg.has_parameters_fp16()) throw LayoutError("the weights hold fp16 parameters already");
  PolicyWeights out = msg;
  out.clear_parameters();
  std::string bytes(static_cast<size_t>(msg.parameters_size()) * 2, '\0');
  for (int i = 0; i < msg.parameters_size(); ++i) {
    const float x = msg.parameters(i);
    if (!std::isfinite(x) || std::fabs(x) > 65504.0f)
      throw LayoutError("weights value " + std::to_string(i) + " is " + std::to_string(x) + ", beyond fp16's range (65504)");
    const uint16_t bits = Eigen::numext::bit_cast<uint16_t>(Eigen::half(x));
    bytes[2 * static_cast<size_t>(i)] = static_cast<char>(bits & 0xff);
    bytes[2 * static_cast<size_t>(i) + 1] = static_cast<char>(bits >> 8);
  }
  out.set_parameters_fp16(std::move(bytes));
  return out;
}

void SaveWeightsFile(const std::string& path, const PolicyWeights& msg) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out || !msg.SerializeToOstream(&out)) throw IoError("cannot write weights to " + tmp);
    out.flush();
    if (!out) throw IoError("cannot write weights to " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw IoError("cannot rename " + tmp + " to " + path);
}

PolicyWeights LoadWeightsFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot open weights file " + path);
  PolicyWeights msg;
  if (!msg.ParseFromIstream(&in)) throw IoError("weights file " + path + " does not parse as qs.PolicyWeights");
  return msg;
}

}  // namespace qs::nn
