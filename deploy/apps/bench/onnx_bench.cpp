// qs-bench onnx: one env step of an exported policy at batch 1, OpenCV's dnn against our
// PolicyNet::Act, on the same observations.
//
//   qs-bench onnx [--policy models/NAME | --policy FILE --config F] [--weight-format fixed16|fp32]
//                 [--episode-steps N] [--reps R] [--threads T]
//
// The policy (default models/multi-room) is exported as qs-export does (to a temporary file),
// and a reference run of N steps in SearchEnv gives the observations. A repetition steps the N
// observations through one runtime, carrying h and c; the repetitions alternate (ours, OpenCV,
// ours, ...) so that load from other processes falls on both alike. Figures are medians:
//   policynet_ms_per_step_b1  PolicyNet::Act for one env (argmax), the baseline;
//   opencv_ms_per_step_b1     cv::dnn::Net forward (setInput of each input, forward of the four
//                             outputs), with the ratio to the baseline.
// Both runtimes get T threads (OpenMP for ours, cv::setNumThreads for OpenCV).
#include <omp.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <opencv2/core/utility.hpp>
#include <opencv2/core/version.hpp>
#include <string>
#include <vector>

#include "common/cli.h"
#include "common/config/run_config.h"
#include "common/config/text_config.h"
#include "common/nn/weights_io.h"
#include "deploy/apps/bench/bench_cli.h"
#include "deploy/apps/bench/benches.h"
#include "deploy/apps/bench/report.h"
#include "deploy/apps/export/opencv_policy.h"
#include "deploy/apps/export/policy_onnx.h"
#include "deploy/apps/export/reference_episode.h"

namespace qs::bench {

int RunOnnxBench(const std::vector<std::string>& args) {
  CommandLine cli("qs-bench onnx", "Batch-1 latency of an exported policy: OpenCV dnn against PolicyNet::Act.");
  cli.AddFlag("--policy", "P", "a model folder (weights.pb + config.pbtxt), or a weights file with --config for its network", "models/multi-room");
  cli.AddFlag("--weight-format", "F", "fixed16 | fp32 Gemm weights in the exported model", "fixed16");
  cli.AddFlag("--episode-steps", "N", "observations of the reference run stepped per repetition", "128");
  cli.AddFlag("--reps", "R", "repetitions of each runtime", "5");
  cli.AddFlag("--threads", "T", "threads of each runtime", "1");
  cli.AddRunConfigFlags();
  if (!ParseSubcommand(&cli, args)) return 0;
  const int steps = cli.GetInt("--episode-steps"), reps = cli.GetInt("--reps"), threads = cli.GetInt("--threads");
  RequireRange("--episode-steps", steps, 1, 100000);
  RequireRange("--reps", reps, 1, 100);
  RequireRange("--threads", threads, 1, 256);
  const exporter::Precision precision = exporter::ParsePrecision("--weight-format", cli.Get("--weight-format"));
  const std::string precision_name = exporter::PrecisionName(precision);

  const bool folder = std::filesystem::is_directory(cli.Get("--policy"));
  std::string weights = folder ? cli.Get("--policy") + "/weights.pb" : cli.Get("--policy");
  RunConfig cfg = folder ? cli.LoadRunConfigOr(cli.Get("--policy") + "/config.pbtxt") : cli.LoadRunConfig();
  ValidateRunConfig(cfg);
  nn::PolicyNet net(nn::FromProto(cfg.network()));
  nn::LoadWeightsProto(nn::LoadWeightsFile(weights), &net);
  exporter::PolicyOnnxOptions options;
  options.network = cfg.network();
  options.env = cfg.env();
  options.precision = precision;
  const onnx::ModelProto model = exporter::PolicyToOnnx(net, options);
  exporter::CheckOnnxModel(model);
  const std::string onnx = (std::filesystem::temp_directory_path() / ("qs-bench-onnx-" + std::to_string(::getpid()) + ".onnx")).string();
  exporter::WriteOnnxFile(onnx, model);
  const double onnx_mb = static_cast<double>(std::filesystem::file_size(onnx)) / 1e6;
  exporter::RoundAsExported(net.layout(), precision, net.params());

  omp_set_num_threads(1);  // the reference run is not timed
  const auto ref = exporter::RunReferenceEpisodes(&net, cfg, cfg.seeds().eval_base(), steps);
  omp_set_num_threads(threads);
  cv::setNumThreads(threads);
  exporter::OpenCvPolicy opencv(onnx, net.config());
  std::filesystem::remove(onnx);

  const nn::PolicyNetConfig& nc = net.config();
  std::vector<float> h(nc.state_size()), c(h.size()), logits(nc.n_actions);
  Rng unused(0);
  auto ours = [&] {
    const double t0 = NowSeconds();
    for (const auto& r : ref) {
      const uint8_t start = r.episode_start ? 1 : 0;
      int32_t action = 0;
      float logp = 0, value = 0;
      net.Act({nn::PackedObs(r.planes.data(), r.action_vector.data(), nc.image_size, nc.inputs), &start, h.data(),
               c.data(), 1},
              {h.data(), c.data(), &action, &logp, &value, logits.data()}, nn::ActMode::kGreedy, &unused);
    }
    return (NowSeconds() - t0) * 1e3 / steps;
  };
  auto theirs = [&] {
    const double t0 = NowSeconds();
    float value = 0;
    for (const auto& r : ref) opencv.Step(r.episode_start, r.planes.data(), r.action_vector.data(), logits.data(), &value);
    return (NowSeconds() - t0) * 1e3 / steps;
  };
  ours();  // warm-up: workspaces, OpenCV's layer allocation
  theirs();
  std::vector<double> ours_ms, theirs_ms;
  for (int r = 0; r < reps; ++r) {
    ours_ms.push_back(ours());
    theirs_ms.push_back(theirs());
  }
  const double base = Median(ours_ms), cv_ms = Median(theirs_ms);
  const std::string extra = "\"model\": \"" + Escape(weights) + "\", \"precision\": \"" + precision_name +
                            "\", \"threads\": " + std::to_string(threads) + ", \"steps\": " + std::to_string(steps) +
                            ", \"parameters\": " + std::to_string(net.num_params()) + ", \"onnx_mb\": " +
                            std::to_string(onnx_mb) + ", \"opencv\": \"" + CV_VERSION + "\"";
  Print({"onnx", "policynet_ms_per_step_b1", "ms", base, "", 0, reps, extra});
  Print({"onnx", "opencv_ms_per_step_b1", "ms", cv_ms, "policynet_ms_per_step_b1", cv_ms / base, reps, extra});
  return 0;
}

}  // namespace qs::bench
