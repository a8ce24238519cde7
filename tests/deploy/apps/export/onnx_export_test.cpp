// The exported ONNX model against PolicyNet: the same observations of real SearchEnv episodes
// fed to OpenCV's dnn (a runtime that is not ours) and to PolicyNet::Act, h and c carried
// through the loop by each. Logits and value agree within 1e-4 (scaled), the argmax actions are
// identical, for every network option and observation switch the shipped models use.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "common/io/temp_dir.h"
#include "common/nn/policy_net.h"
#include "deploy/apps/export/policy_metadata.h"
#include "deploy/apps/export/policy_onnx.h"
#include "proto/config.pb.h"
#include "tests/deploy/apps/export/export_check.h"

namespace qs::exporter {
namespace {

using check::Agreement;
using check::CompareWithOpenCv;

RunConfig ConfigWith(const NetworkConfig& network) {
  RunConfig cfg;
  cfg.mutable_scenario()->set_preset("multi-room");
  *cfg.mutable_network() = network;
  return cfg;
}

class OnnxExportTest : public ::testing::Test {
 protected:
  // Exports net (built from cfg.network()), checks and writes it; returns the file.
  std::string Export(const nn::PolicyNet& net, const RunConfig& cfg, Precision precision, const std::string& name) {
    PolicyOnnxOptions o;
    o.network = cfg.network();
    o.env = cfg.env();
    o.precision = precision;
    o.weights_version = 3;
    const onnx::ModelProto model = PolicyToOnnx(net, o);
    CheckOnnxModel(model);
    const std::string path = tmp_ / name;
    WriteOnnxFile(path, model);
    return path;
  }

  // A reduced network of `network`'s options, its policy sharpened, exported at `precision` and
  // compared over `steps` steps from world seed 5.
  Agreement Check(const NetworkConfig& network, Precision precision, int steps) {
    const RunConfig cfg = ConfigWith(network);
    nn::PolicyNet net(nn::FromProto(cfg.network()));
    check::SharpenPolicy(&net);
    const std::string onnx = Export(net, cfg, precision, "model.onnx");
    RoundAsExported(net.layout(), precision, net.params());
    const auto ref = RunReferenceEpisodes(&net, cfg, 5, steps);
    return CompareWithOpenCv(onnx, net.config(), ref);
  }

  const qs::io::TempDir tmp_;
};

// The shipped models' network (two-layer heads, a critic LSTM), reduced in width, over one whole
// episode of the time budget: an untrained policy never succeeds, so it runs all 512 steps.
TEST_F(OnnxExportTest, Sb3NetworkMatchesPolicyNetOverA512StepEpisode) {
  NetworkConfig n = check::ReducedNetwork();
  n.set_head_hidden_first(8);
  n.set_critic_lstm(true);
  const RunConfig cfg = ConfigWith(n);
  nn::PolicyNet net(nn::FromProto(cfg.network()));
  check::SharpenPolicy(&net);
  const std::string onnx = Export(net, cfg, Precision::kFp32, "sb3.onnx");
  const auto ref = RunReferenceEpisodes(&net, cfg, 5, 512);
  ASSERT_EQ(ref.size(), 512u);
  EXPECT_TRUE(ref[0].episode_start);
  EXPECT_EQ(std::count_if(ref.begin(), ref.end(), [](const ReferenceStep& r) { return r.episode_start; }), 1)
      << "expected one full-length episode";
  std::map<int, int> actions;
  for (const auto& r : ref) ++actions[r.action];
  EXPECT_GE(actions.size(), 2u) << "a policy that always takes one action would make the argmax check vacuous";
  const Agreement a = CompareWithOpenCv(onnx, net.config(), ref);
  EXPECT_EQ(a.same_action, 512);
  EXPECT_LT(a.logit_error, 1e-4);
  EXPECT_LT(a.value_error, 1e-4);
  EXPECT_GT(a.logit_error, 0) << "identical to the bit: is OpenCV really computing anything?";
}

struct Variant {
  std::string name;
  void (*apply)(NetworkConfig*);
};

void PrintTo(const Variant& v, std::ostream* os) { *os << v.name; }  // readable CTest names

class OnnxExportVariantTest : public OnnxExportTest, public ::testing::WithParamInterface<Variant> {};

// Every other option and observation switch, on a shorter run (the graph differs, the loop not).
TEST_P(OnnxExportVariantTest, MatchesPolicyNet) {
  NetworkConfig n = check::ReducedNetwork();
  GetParam().apply(&n);
  const Agreement a = Check(n, Precision::kFp32, 64);
  EXPECT_EQ(a.same_action, a.steps);
  EXPECT_LT(a.logit_error, 1e-4);
  EXPECT_LT(a.value_error, 1e-4);
}

INSTANTIATE_TEST_SUITE_P(
    Options, OnnxExportVariantTest,
    ::testing::Values(Variant{"SharedLstmOneHeadLayer", [](NetworkConfig*) {}},
                      Variant{"CriticDetached", [](NetworkConfig* n) { n->set_critic_detached(true); n->set_head_hidden_first(8); }},
                      Variant{"NoDepth", [](NetworkConfig* n) { n->set_use_depth(false); n->set_critic_lstm(true); }},
                      Variant{"NoEntropyMaps",
                              [](NetworkConfig* n) {
                                n->set_use_local_map(false);
                                n->set_use_global_map(false);
                                n->set_critic_lstm(true);
                                n->set_head_hidden_first(8);
                              }},
                      Variant{"NoActionVector", [](NetworkConfig* n) { n->set_use_action_vector(false); }},
                      Variant{"ActionVectorOnly",
                              [](NetworkConfig* n) {
                                n->set_use_depth(false);
                                n->set_use_local_map(false);
                                n->set_use_global_map(false);
                              }}),
    [](const ::testing::TestParamInfo<Variant>& info) { return info.param.name; });

// 16-bit fixed-point Gemm weights: the model computes PolicyNet with its weights as stored.
TEST_F(OnnxExportTest, Fixed16ModelComputesTheNetworkWithItsWeightsAsStored) {
  NetworkConfig n = check::ReducedNetwork();
  n.set_critic_lstm(true);
  n.set_head_hidden_first(8);
  const Agreement a = Check(n, Precision::kFixed16, 128);
  EXPECT_EQ(a.same_action, a.steps);
  EXPECT_LT(a.logit_error, 1e-4);
  EXPECT_LT(a.value_error, 1e-4);
}

// The FC layers hold most parameters (as in the thesis network): fixed16 about halves the file.
TEST_F(OnnxExportTest, Fixed16AboutHalvesTheFile) {
  NetworkConfig n = check::ReducedNetwork();
  n.set_encoder_features(64);
  const RunConfig cfg = ConfigWith(n);
  nn::PolicyNet net(nn::FromProto(cfg.network()));
  const auto fp32 = std::filesystem::file_size(Export(net, cfg, Precision::kFp32, "a.onnx"));
  const auto fixed16 = std::filesystem::file_size(Export(net, cfg, Precision::kFixed16, "b.onnx"));
  EXPECT_GT(fp32, static_cast<uintmax_t>(net.num_params()) * 4);
  EXPECT_LT(fixed16, fp32 * 0.6);  // 0.56 here, 0.52 for the shipped network (scales and nodes weigh less)
}

TEST_F(OnnxExportTest, MetadataDescribesTheNetworkAndTheObservation) {
  NetworkConfig n = check::ReducedNetwork();
  n.set_use_local_map(false);
  n.set_critic_lstm(true);
  const RunConfig cfg = ConfigWith(n);
  nn::PolicyNet net(nn::FromProto(cfg.network()));
  PolicyOnnxOptions o;
  o.network = cfg.network();
  o.env = cfg.env();
  const onnx::ModelProto model = PolicyToOnnx(net, o);
  std::map<std::string, std::string> meta;
  for (const auto& e : model.metadata_props()) meta[e.key()] = e.value();
  char hash[32];
  std::snprintf(hash, sizeof hash, "0x%016llx", static_cast<unsigned long long>(net.layout().Hash()));
  EXPECT_EQ(meta["quadsearch.format"], kFormat);
  EXPECT_EQ(meta["quadsearch.layout_hash"], hash);
  EXPECT_EQ(meta["quadsearch.inputs"], "depth,global_map,action_vector,h,c");
  EXPECT_EQ(meta["quadsearch.outputs"], "logits,value,h_out,c_out");
  EXPECT_EQ(meta["quadsearch.image_size"], "84");
  EXPECT_EQ(meta["quadsearch.n_actions"], "6");
  EXPECT_EQ(meta["quadsearch.action_vector_size"], "9");
  EXPECT_EQ(meta["quadsearch.state_size"], "32");
  EXPECT_NE(meta["quadsearch.actions"].find("0 forward,1 up,2 down,3 yaw_left,4 yaw_right,5 nothing"), std::string::npos);
  EXPECT_NE(meta["quadsearch.depth"].find("0..255 = 0..10 m"), std::string::npos) << meta["quadsearch.depth"];
  EXPECT_NE(meta["quadsearch.image_encoding"].find("uint8 [1,1,84,84]"), std::string::npos);
  EXPECT_EQ(model.graph().input(0).type().tensor_type().elem_type(), onnx::TensorProto::UINT8);
  EXPECT_NE(meta["quadsearch.network"].find("use_local_map: false"), std::string::npos) << meta["quadsearch.network"];
  // The graph's inputs are the ones the metadata names, in its order.
  std::string inputs;
  for (const auto& i : model.graph().input()) inputs += (inputs.empty() ? "" : ",") + i.name();
  EXPECT_EQ(inputs, meta["quadsearch.inputs"]);
}

// The checker and shape inference run on what is written: a broken graph does not get through.
TEST_F(OnnxExportTest, CheckRefusesABrokenGraphWithOneLine) {
  const RunConfig cfg = ConfigWith(check::ReducedNetwork());
  nn::PolicyNet net(nn::FromProto(cfg.network()));
  PolicyOnnxOptions o;
  o.network = cfg.network();
  onnx::ModelProto model = PolicyToOnnx(net, o);
  EXPECT_NO_THROW(CheckOnnxModel(model));
  onnx::ModelProto dangling = model;
  dangling.mutable_graph()->mutable_node(3)->set_input(0, "no_such_tensor");
  try {
    CheckOnnxModel(dangling);
    ADD_FAILURE() << "a node reading an undefined tensor passed the check";
  } catch (const ExportError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_tensor"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
  onnx::ModelProto misshapen = model;
  misshapen.mutable_graph()->mutable_output(0)->mutable_type()->mutable_tensor_type()->mutable_shape()->mutable_dim(1)->set_dim_value(7);
  EXPECT_THROW(CheckOnnxModel(misshapen), ExportError) << "declared logits [1,7] for a [1,6] Gemm";
}

TEST(Fixed16Test, RoundTripsWithinHalfAStepOfItsRow) {
  const std::vector<float> w = {0.5f, -0.25f, 1e-6f, -0.5f, 0.0f, 0.0f, 0.0f, 0.0f, 3.0f, -1e-3f, 2.9999f, 7e-4f};
  const Fixed16 f = ToFixed16(w.data(), 3, 4);
  for (int64_t r = 0; r < 3; ++r) {
    float peak = 0;
    for (int j = 0; j < 4; ++j) peak = std::max(peak, std::abs(w[r * 4 + j]));
    for (int j = 0; j < 4; ++j) {
      const int64_t i = r * 4 + j;
      EXPECT_LE(std::abs(Fixed16Value(f, 4, r, j) - w[i]), peak / (2 * kFixed16Max) * 1.0001 + 1e-12) << r << "," << j;
      EXPECT_LE(std::abs(256 * f.hi[i] + f.lo[i]), kFixed16Max);
    }
  }
  EXPECT_EQ(256 * f.hi[3] + f.lo[3], -kFixed16Max) << "a row's largest weight takes the full range";
  EXPECT_EQ(Fixed16Value(f, 4, 0, 0), 0.5f);
  EXPECT_EQ(Fixed16Value(f, 4, 1, 2), 0.0f) << "an all-zero row";
  // lo spans int8 from -128 to 127 where q mod 256 needs it.
  const std::vector<float> edges = {32512.0f, 128.0f, -128.0f, 127.0f, 383.0f, -32512.0f};
  const Fixed16 e = ToFixed16(edges.data(), 1, 6);
  for (int j = 0; j < 6; ++j) EXPECT_EQ(Fixed16Value(e, 6, 0, j), edges[j]) << j;
}

}  // namespace
}  // namespace qs::exporter
