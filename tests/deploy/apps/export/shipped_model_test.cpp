// The shipped multi-room policy (models/multi-room: head_hidden_first 256, critic LSTM, 5.0 M
// parameters) exported as qs-export does by default (16-bit fixed-point Gemm weights) and run by
// OpenCV's dnn over 512 steps of real episodes, h and c carried through: within 1e-4 of
// PolicyNet::Act with the weights as stored, the same argmax actions, and the same actions as
// the fp32 weights it was trained as. The file fits the 16 MB limit of docs/deployment.md.
#include <gtest/gtest.h>

#include <filesystem>

#include "common/config/run_config.h"
#include "common/config/text_config.h"
#include "common/io/temp_dir.h"
#include "common/nn/weights_io.h"
#include "deploy/apps/export/policy_onnx.h"
#include "proto/config.pb.h"
#include "tests/deploy/apps/export/export_check.h"

namespace qs::exporter {
namespace {

constexpr int kSteps = 512;

TEST(ShippedModelExportTest, MultiRoomFixed16MatchesOverAFullEpisodeInOpenCv) {
  RunConfig cfg;
  LoadConfigFile("models/multi-room/config.pbtxt", &cfg);
  // The policy trained with bf16 products; the exported model computes in fp32, as ONNX runtimes
  // do, so the reference it is held to is PolicyNet in fp32 too.
  cfg.mutable_network()->set_precision("fp32");
  ValidateRunConfig(cfg);
  nn::PolicyNet trained(nn::FromProto(cfg.network()));
  nn::LoadWeightsProto(nn::LoadWeightsFile("models/multi-room/weights.pb"), &trained);
  nn::PolicyNet stored(trained.config());  // the weights as the file holds them
  std::copy(trained.params(), trained.params() + trained.num_params(), stored.params());
  RoundAsExported(stored.layout(), Precision::kFixed16, stored.params());

  PolicyOnnxOptions o;
  o.network = cfg.network();
  o.env = cfg.env();
  o.precision = Precision::kFixed16;
  const onnx::ModelProto model = PolicyToOnnx(trained, o);
  CheckOnnxModel(model);
  const qs::io::TempDir tmp;
  const std::string path = tmp / "multi-room.onnx";
  WriteOnnxFile(path, model);
  const auto bytes = std::filesystem::file_size(path);
  EXPECT_LE(bytes, 16u * 1000 * 1000) << "the exported multi-room model must fit 16 MB";
  std::printf("multi-room.onnx: %.2f MB\n", bytes / 1e6);

  // Episodes of evaluation worlds, acted on by the stored weights' argmax.
  const auto ref = RunReferenceEpisodes(&stored, cfg, cfg.seeds().eval_base(), kSteps);
  const check::Agreement a = check::CompareWithOpenCv(path, stored.config(), ref);
  EXPECT_EQ(a.same_action, kSteps);
  EXPECT_LT(a.logit_error, 1e-4);
  EXPECT_LT(a.value_error, 1e-4);

  // What fixed16 storage costs: the trained fp32 network on the same observations.
  nn::PolicyNet& net = trained;
  std::vector<float> h(net.config().state_size()), c(h.size()), logits(net.config().n_actions);
  int same = 0;
  double logit_error = 0, value_error = 0;
  Rng unused(0);
  for (const ReferenceStep& r : ref) {
    const uint8_t start = r.episode_start ? 1 : 0;  // Act zeroes the state entering this step
    int32_t action = 0;
    float logp = 0, value = 0;
    net.Act({nn::PackedObs(r.planes.data(), r.action_vector.data(), net.config().image_size, net.config().inputs),
             &start, h.data(), c.data(), 1},
            {h.data(), c.data(), &action, &logp, &value, logits.data()}, nn::ActMode::kGreedy, &unused);
    same += action == r.action;
    logit_error = std::max(logit_error, check::ScaledError(logits, r.logits, 1e-6));
    value_error = std::max(value_error, check::ScaledError({value}, {r.value}, 1.0));
  }
  std::printf("fixed16 against fp32 weights over %d steps: %d same actions, largest errors: logits %.3g (scaled), "
              "value %.3g; OpenCV against PolicyNet: logits %.3g, value %.3g\n",
              kSteps, same, logit_error, value_error, a.logit_error, a.value_error);
  EXPECT_EQ(same, kSteps) << "fixed16 weights change the trained policy's actions";
  // Measured 3.7e-5 and 2.4e-5 for the 5 M policy of docs/deployment.md's table, 1.9e-5 and 2.1e-5
  // for the policy shipped since: the stored model is within the 1e-4 of the trained weights
  // too, not only of itself.
  EXPECT_LT(logit_error, 1e-4);
  EXPECT_LT(value_error, 1e-4);
}

}  // namespace
}  // namespace qs::exporter
