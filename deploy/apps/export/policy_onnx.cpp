#include "deploy/apps/export/policy_onnx.h"

#include <map>

#include "common/error.h"
#include "common/io/posix_file.h"
#include "common/nn/conv2d.h"
#include "deploy/apps/export/policy_metadata.h"
#include "onnx/checker.h"
#include "onnx/defs/schema.h"
#include "onnx/shape_inference/implementation.h"

namespace qs::exporter {
namespace {

// The ONNX library's messages may span lines; errors here are one line.
std::string OneLine(std::string s) {
  for (char& ch : s)
    if (ch == '\n' || ch == '\r') ch = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

// Writes the graph of PolicyNet's Forward for one step of one env, tensor by tensor.
class PolicyGraph {
 public:
  PolicyGraph(const nn::PolicyNet& net, Precision precision, onnx::GraphProto* graph)
      : net_(net), cfg_(net.config()), precision_(precision), g_(graph) {}

  void Build() {
    const int64_t S = cfg_.image_size, H = cfg_.lstm_hidden, state = cfg_.state_size();
    const std::string scale = g_.Constant("input_scale", {1}, {1.0f / 255.0f});
    std::vector<std::string> features;
    for (int k = 0; k < nn::PolicyNetConfig::kImages; ++k) {
      if (!cfg_.inputs.image[k]) continue;
      // The observation's bytes as they are (uint8), cast and scaled to [0, 1] here as PolicyNet does.
      const std::string input = ImageInputName(k), p = kImageNames[k];
      g_.AddInput(input, {1, 1, S, S}, onnx::TensorProto::UINT8);
      auto* cast = g_.Node("Cast", p + ".to_float", {input});
      OnnxGraph::SetInt(cast, "to", onnx::TensorProto::FLOAT);
      features.push_back(Encoder(p, g_.Op("Mul", p + ".scale", {cast->output(0), scale})));
    }
    if (cfg_.inputs.action_vector) {
      g_.AddInput("action_vector", {1, cfg_.action_vector_size});
      features.push_back(Relu("action.fc", Dense("action.fc", "action_vector")));
    }
    g_.AddInput("h", {1, state});
    g_.AddInput("c", {1, state});
    const std::string x = features.size() == 1 ? features[0] : Concat("features", features, "");

    std::string actor_h, critic_in;
    if (cfg_.critic_lstm) {
      // The state is [h_actor, h_critic]: each LSTM steps on its half.
      auto* hs = g_.Node("Split", "h.split", {"h"}, {"h.actor", "h.critic"});
      OnnxGraph::SetInt(hs, "axis", 1);
      OnnxGraph::SetInts(hs, "split", {H, H});
      auto* cs = g_.Node("Split", "c.split", {"c"}, {"c.actor", "c.critic"});
      OnnxGraph::SetInt(cs, "axis", 1);
      OnnxGraph::SetInts(cs, "split", {H, H});
      const auto [ha, ca] = LstmStep("lstm", x, "h.actor", "c.actor", "", "");
      const auto [hc, cc] = LstmStep("critic_lstm", x, "h.critic", "c.critic", "", "");
      Concat("h_out", {ha, hc}, "h_out");
      Concat("c_out", {ca, cc}, "c_out");
      actor_h = ha;
      critic_in = hc;
    } else {
      LstmStep("lstm", x, "h", "c", "h_out", "c_out");
      actor_h = critic_in = "h_out";
    }
    Head("actor", actor_h, "logits");
    Head("critic", critic_in, "value");
    g_.AddOutput("logits", {1, cfg_.n_actions});
    g_.AddOutput("value", {1, 1});
    g_.AddOutput("h_out", {1, state});
    g_.AddOutput("c_out", {1, state});
  }

 private:
  std::vector<float> Values(const std::string& tensor) const {
    const nn::ParamTensor& t = net_.layout().Find(tensor);
    return std::vector<float>(net_.params() + t.offset, net_.params() + t.offset + t.size());
  }
  std::string Relu(const std::string& name, const std::string& x) { return g_.Op("Relu", name + ".relu", {x}); }
  std::string Concat(const std::string& name, const std::vector<std::string>& parts, const std::string& out) {
    auto* n = g_.Node("Concat", name, parts, {out.empty() ? name : out});
    OnnxGraph::SetInt(n, "axis", 1);
    return n->output(0);
  }

  // y = x·Wᵀ (+ bias) for w [out, in] (in the graph's column order), at the export's precision;
  // `out` names y (empty: a name of its own).
  std::string Linear(const std::string& layer, const std::string& x, const std::vector<int64_t>& shape,
                     const std::vector<float>& w, const std::vector<float>* bias, const std::string& out) {
    const std::string y = out.empty() ? layer : out;
    std::vector<std::string> gemm_in{x};
    if (precision_ == Precision::kFp32) {
      gemm_in.push_back(g_.Constant(layer + ".weight", shape, w));
      if (bias) gemm_in.push_back(g_.Constant(layer + ".bias", {shape[0]}, *bias));
      OnnxGraph::SetInt(g_.Node("Gemm", layer, gemm_in, {y}), "transB", 1);
      return y;
    }
    // 16-bit fixed point (fixed16.h): q = 256·hi + lo, y = (x·qᵀ) ⊙ scale (+ bias). 256·hi is
    // eight doublings (Add of a constant to itself), because OpenCV 4.6 folds Add of equal-shaped
    // constants when it loads the model but not Mul by a scalar; q is then one fp32 constant and
    // the step one Gemm, as fast as the fp32 model.
    const Fixed16 f = ToFixed16(w.data(), shape[0], shape[1]);
    std::string hi = g_.Int8Constant(layer + ".weight_hi", shape, f.hi);
    for (int k = 1; k <= 8; ++k) hi = g_.Op("Add", layer + ".weight_hi_x" + std::to_string(1 << k), {hi, hi});
    const std::string q = g_.Op("Add", layer + ".weight_q", {hi, g_.Int8Constant(layer + ".weight_lo", shape, f.lo)});
    auto* gemm = g_.Node("Gemm", layer + ".q", {x, q});
    OnnxGraph::SetInt(gemm, "transB", 1);
    const std::string scale = g_.Constant(layer + ".scale", {shape[0]}, f.scale);
    if (!bias) return g_.Node("Mul", layer, {gemm->output(0), scale}, {y})->output(0);
    const std::string scaled = g_.Op("Mul", layer + ".scaled", {gemm->output(0), scale});
    return g_.Node("Add", layer + ".add_bias", {scaled, g_.Constant(layer + ".bias", {shape[0]}, *bias)}, {y})->output(0);
  }

  // A Linear of the layout (`layer`.weight [out, in], `layer`.bias).
  std::string Dense(const std::string& layer, const std::string& x, const std::string& out = "") {
    const nn::ParamTensor& w = net_.layout().Find(layer + ".weight");
    const std::vector<float> bias = Values(layer + ".bias");
    return Linear(layer, x, w.shape, Values(layer + ".weight"), &bias, out);
  }

  // Conv with our [OC, K, K, IC] weight transposed to ONNX's [OC, IC, K, K].
  std::string Conv(const std::string& layer, const std::string& x, const nn::Conv2dShape& s) {
    const std::vector<float> ours = Values(layer + ".weight");
    std::vector<float> w(ours.size());
    const int64_t K = s.kernel, IC = s.in_c;
    for (int64_t o = 0; o < s.out_c; ++o)
      for (int64_t ky = 0; ky < K; ++ky)
        for (int64_t kx = 0; kx < K; ++kx)
          for (int64_t ic = 0; ic < IC; ++ic)
            w[((o * IC + ic) * K + ky) * K + kx] = ours[((o * K + ky) * K + kx) * IC + ic];
    const std::string wn = g_.Constant(layer + ".weight", {s.out_c, IC, K, K}, w);  // small: fp32 always
    const std::string bn = g_.Constant(layer + ".bias", {s.out_c}, Values(layer + ".bias"));
    auto* n = g_.Node("Conv", layer, {x, wn, bn});
    OnnxGraph::SetInts(n, "kernel_shape", {K, K});
    OnnxGraph::SetInts(n, "strides", {s.stride, s.stride});
    return Relu(layer, n->output(0));
  }

  // NatureCNN on one scaled image [1, 1, S, S] -> [1, F] post-ReLU.
  std::string Encoder(const std::string& p, const std::string& x) {
    const int64_t S = cfg_.image_size;
    const nn::Conv2dShape c1{S, S, 1, cfg_.conv1_channels, 8, 4};
    const nn::Conv2dShape c2{c1.out_h(), c1.out_w(), c1.out_c, cfg_.conv2_channels, 4, 2};
    const nn::Conv2dShape c3{c2.out_h(), c2.out_w(), c2.out_c, cfg_.conv3_channels, 3, 1};
    std::string a = Conv(p + ".conv1", x, c1);
    a = Conv(p + ".conv2", a, c2);
    a = Conv(p + ".conv3", a, c3);
    auto* flat = g_.Node("Flatten", p + ".flatten", {a});
    OnnxGraph::SetInt(flat, "axis", 1);
    // Our FC reads the [OH, OW, C] activation in (y, x, c) order; Flatten of NCHW gives (c, y, x):
    // permute the weight's columns so that the same weight meets the same activation.
    const std::string layer = p + ".fc";
    const std::vector<float> ours = Values(layer + ".weight");
    const int64_t F = cfg_.encoder_features, C = c3.out_c, HW = c3.out_h() * c3.out_w(), in = C * HW;
    std::vector<float> w(ours.size());
    for (int64_t f = 0; f < F; ++f)
      for (int64_t yx = 0; yx < HW; ++yx)
        for (int64_t c = 0; c < C; ++c) w[f * in + c * HW + yx] = ours[f * in + yx * C + c];
    const std::vector<float> bias = Values(layer + ".bias");
    return Relu(layer, Linear(layer, flat->output(0), {F, in}, w, &bias, ""));
  }

  // One step of PyTorch's LSTM cell, gate order i, f, g, o, as PolicyNet computes it:
  // gates = x·W_ihᵀ + (b_ih + b_hh) + h·W_hhᵀ; c' = f⊙c + i⊙g; h' = o⊙tanh(c').
  std::pair<std::string, std::string> LstmStep(const std::string& p, const std::string& x, const std::string& h,
                                               const std::string& c, const std::string& h_out,
                                               const std::string& c_out) {
    const int64_t H = cfg_.lstm_hidden;
    const nn::ParamTensor& wih = net_.layout().Find(p + ".weight_ih");
    const nn::ParamTensor& whh = net_.layout().Find(p + ".weight_hh");
    std::vector<float> bias = Values(p + ".bias_ih");
    const std::vector<float> bhh = Values(p + ".bias_hh");
    for (size_t i = 0; i < bias.size(); ++i) bias[i] += bhh[i];  // the sum PolicyNet adds, in float
    const std::string xin = Linear(p + ".input", x, wih.shape, Values(p + ".weight_ih"), &bias, "");
    const std::string rec = Linear(p + ".recurrent", h, whh.shape, Values(p + ".weight_hh"), nullptr, "");
    const std::string gates = g_.Op("Add", p + ".gates", {xin, rec});
    auto* split = g_.Node("Split", p + ".split", {gates}, {p + ".i_pre", p + ".f_pre", p + ".g_pre", p + ".o_pre"});
    OnnxGraph::SetInt(split, "axis", 1);
    OnnxGraph::SetInts(split, "split", {H, H, H, H});
    const std::string i = g_.Op("Sigmoid", p + ".i", {p + ".i_pre"});
    const std::string f = g_.Op("Sigmoid", p + ".f", {p + ".f_pre"});
    const std::string gg = g_.Op("Tanh", p + ".g", {p + ".g_pre"});
    const std::string o = g_.Op("Sigmoid", p + ".o", {p + ".o_pre"});
    const std::string fc = g_.Op("Mul", p + ".f_c", {f, c});
    const std::string ig = g_.Op("Mul", p + ".i_g", {i, gg});
    const std::string c_new = g_.Node("Add", p + ".c_out", {fc, ig}, {c_out.empty() ? p + ".c_out" : c_out})->output(0);
    const std::string tc = g_.Op("Tanh", p + ".tanh_c", {c_new});
    const std::string h_new = g_.Node("Mul", p + ".h_out", {o, tc}, {h_out.empty() ? p + ".h_out" : h_out})->output(0);
    return {h_new, c_new};
  }

  // [fc0 ─ReLU─] fc1 ─ReLU─ out, into the graph output `out`.
  void Head(const std::string& p, const std::string& x, const std::string& out) {
    std::string a = x;
    if (cfg_.head_hidden_first > 0) a = Relu(p + ".fc0", Dense(p + ".fc0", a));
    a = Relu(p + ".fc1", Dense(p + ".fc1", a));
    Dense(p + ".out", a, out);
  }

  const nn::PolicyNet& net_;
  const nn::PolicyNetConfig& cfg_;
  Precision precision_;
  OnnxGraph g_;
};

}  // namespace

Precision ParsePrecision(const std::string& flag, const std::string& name) {
  if (name == "fixed16") return Precision::kFixed16;
  if (name == "fp32") return Precision::kFp32;
  throw ConfigError(flag + " " + name + ": allowed fixed16 or fp32");
}

const char* PrecisionName(Precision precision) { return precision == Precision::kFp32 ? "fp32" : "fixed16"; }

bool StoredAsFixed16(const nn::ParamTensor& tensor, Precision precision) {
  return precision == Precision::kFixed16 && tensor.shape.size() == 2;
}

void RoundAsExported(const nn::ParamLayout& layout, Precision precision, float* params) {
  for (const nn::ParamTensor& t : layout.tensors()) {
    if (!StoredAsFixed16(t, precision)) continue;
    // Per row, so the encoder FC's column permutation (PolicyGraph::Encoder) changes nothing.
    const int64_t rows = t.shape[0], cols = t.shape[1];
    float* w = params + t.offset;
    const Fixed16 f = ToFixed16(w, rows, cols);
    for (int64_t r = 0; r < rows; ++r)
      for (int64_t j = 0; j < cols; ++j) w[r * cols + j] = Fixed16Value(f, cols, r, j);
  }
}

onnx::ModelProto PolicyToOnnx(const nn::PolicyNet& net, const PolicyOnnxOptions& options) {
  // The metadata describes options.network: it must be the network the weights are for.
  if (nn::CountParameters(options.network) != net.num_params())
    throw ExportError("the network config given for the metadata is not the network being exported");
  onnx::ModelProto model;
  model.set_ir_version(onnx::IR_VERSION);
  model.set_producer_name("quadsearch qs-export");
  model.set_producer_version("1");
  model.set_domain("quadsearch");
  model.set_model_version(static_cast<int64_t>(options.weights_version));
  model.set_doc_string("quadsearch target-search policy, one env step per call (docs/deployment.md)");
  onnx::OperatorSetIdProto* opset = model.add_opset_import();
  opset->set_domain("");
  opset->set_version(kOnnxOpset);
  onnx::GraphProto* graph = model.mutable_graph();
  graph->set_name("quadsearch_policy_step");
  PolicyGraph(net, options.precision, graph).Build();
  for (const auto& [key, value] : PolicyMetadata(net, options)) {
    onnx::StringStringEntryProto* e = model.add_metadata_props();
    e->set_key(key);
    e->set_value(value);
  }
  return model;
}

void CheckOnnxModel(const onnx::ModelProto& model) {
  try {
    onnx::checker::check_model(model);
    onnx::ModelProto inferred = model;
    inferred.mutable_graph()->clear_value_info();
    // Strict: any node whose shapes do not infer, or contradict the declared outputs, throws.
    onnx::shape_inference::InferShapes(inferred, onnx::OpSchemaRegistry::Instance(),
                                       onnx::ShapeInferenceOptions(true, 1, false));
    std::map<std::string, const onnx::TypeProto*> types;
    for (const auto& v : inferred.graph().value_info()) types[v.name()] = &v.type();
    // Every intermediate value must have received a full static shape.
    for (const auto& node : inferred.graph().node())
      for (const auto& out : node.output()) {
        bool is_output = false;
        for (const auto& o : inferred.graph().output()) is_output |= o.name() == out;
        if (is_output) continue;
        const auto it = types.find(out);
        if (it == types.end() || !it->second->tensor_type().has_shape())
          throw ExportError("ONNX shape inference left '" + out + "' without a shape");
      }
  } catch (const onnx::checker::ValidationError& e) {
    throw ExportError(OneLine(std::string("ONNX checker: ") + e.what()));
  } catch (const onnx::InferenceError& e) {
    throw ExportError(OneLine(std::string("ONNX shape inference: ") + e.what()));
  }
}

void WriteOnnxFile(const std::string& path, const onnx::ModelProto& model) {
  std::string bytes;
  if (!model.SerializeToString(&bytes)) throw IoError(path + ": the ONNX model does not serialise");
  io::WriteFileAtomically(path, bytes);
}

}  // namespace qs::exporter
