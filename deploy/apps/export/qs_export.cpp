// qs-export: a trained policy as an ONNX model of one env step, for runtimes other than ours
// (docs/deployment.md).
//
//   qs-export --policy models/multi-room --onnx multi-room.onnx [--weight-format fixed16|fp32]
//   qs-export --policy runs/mr/checkpoints/weights.pb --config runs/mr/config.pbtxt --onnx mr.onnx
//             [--episode DIR [--episode-seed S] [--episode-steps N]]
//
//   qs-export info WEIGHTS
//       one line: the policy version, the parameters and their precision, the layout hash
//   qs-export weights IN OUT [--fp16]
//       the policy weights of IN (a learner checkpoint, ckpt-*.pb, or a weights file) as a weights
//       file qs-eval reads; --fp16 stores them in half precision, the form models/ ships.
//
// --episode also writes a reference run of the exported policy in SearchEnv (observations and
// PolicyNet's outputs, deploy/apps/export/reference_episode.h) for the onboard example to check against.
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include <omp.h>

#include "common/cli.h"
#include "common/config/run_config.h"
#include "common/config/text_config.h"
#include "common/error.h"
#include "common/logging.h"
#include "common/io/posix_file.h"
#include "common/nn/weights_io.h"
#include "deploy/apps/export/policy_onnx.h"
#include "deploy/apps/export/reference_episode.h"
#include "learner/checkpoint_store.h"

namespace qs {
namespace {
namespace fs = std::filesystem;

// The folder the output goes into must exist and be writable: say so before any work is done.
void CheckWritable(const std::string& flag, const std::string& path) {
  const fs::path parent = fs::absolute(path).parent_path();
  if (fs::is_directory(path)) throw ConfigError(flag + " " + path + ": is a folder, not a file name");
  if (!fs::is_directory(parent)) throw ConfigError(flag + " " + path + ": cannot be written (no folder " + parent.string() + ")");
  if (::access(parent.c_str(), W_OK) != 0) throw ConfigError(flag + " " + path + ": cannot be written (folder " + parent.string() + " is not writable)");
}

// qs-export weights: the one tool that writes weights files from checkpoints and in fp16. A
// checkpoint is told from a weights file by its CRC (checkpoint_store.h): a weights file has none.
int WriteWeights(const std::vector<std::string>& args, bool fp16) {
  if (args.size() != 2) throw ConfigError("weights: give IN (a checkpoint or weights file) and OUT (see --help)");
  const std::string& in = args[0];
  const std::string& out = args[1];
  if (!fs::is_regular_file(in)) throw ConfigError("weights: " + in + ": no such file");
  CheckWritable("weights: OUT", out);
  const std::string bytes = io::ReadFileToString(in, uint64_t{1} << 32);
  PolicyWeights w;
  std::string what;
  try {
    const Checkpoint c = DecodeCheckpointFile(bytes, in);
    w = c.weights();
    what = "checkpoint: update " + std::to_string(c.update_count()) + ", " + std::to_string(c.env_steps()) + " env steps";
  } catch (const IoError& not_a_checkpoint) {
    if (!w.ParseFromString(bytes) || w.layout_size() == 0)
      throw ConfigError("weights: " + in + " is neither a checkpoint (" + not_a_checkpoint.what() + ") nor a weights file");
    what = "weights file";
  }
  try {
    if (fp16) w = nn::ToFp16Weights(w);
  } catch (const nn::LayoutError& e) {
    throw ConfigError("weights: " + in + ": " + e.what());
  }
  nn::SaveWeightsFile(out, w);
  std::printf("wrote %s: policy v%llu from %s (%s), %s parameters, %ju -> %ju bytes\n", out.c_str(),
              static_cast<unsigned long long>(w.version()), in.c_str(), what.c_str(), fp16 ? "fp16" : "fp32",
              static_cast<uintmax_t>(bytes.size()), static_cast<uintmax_t>(fs::file_size(out)));
  return 0;
}

// qs-export info: what a weights file holds, in one line (deploy/workflows/ship-policy.sh reads it).
int DescribeWeights(const std::vector<std::string>& args) {
  if (args.size() != 1) throw ConfigError("info: give one weights file (see --help)");
  PolicyWeights w;
  try {
    w = nn::LoadWeightsFile(args[0]);
  } catch (const IoError& e) {
    throw ConfigError("info: " + std::string(e.what()));
  }
  if (w.layout_size() == 0) throw ConfigError("info: " + args[0] + " is not a weights file (no layout)");
  const bool fp16 = w.has_parameters_fp16();
  std::printf("%s: policy v%llu, %lld parameters in %s, layout hash 0x%016llx\n", args[0].c_str(),
              static_cast<unsigned long long>(w.version()),
              static_cast<long long>(fp16 ? w.parameters_fp16().size() / 2 : w.parameters_size()), fp16 ? "fp16" : "fp32",
              static_cast<unsigned long long>(w.layout_hash()));
  return 0;
}

int Main(int argc, char** argv) {
  CommandLine cli("qs-export",
                  "Writes a trained policy as an ONNX model of one env step (inputs: the observation, h, c;\n"
                  "outputs: logits, value, h_out, c_out), checked by the ONNX checker and shape inference.");
  cli.AddFlag("--policy", "P", "a policy weights file (PolicyWeights) or a model folder (models/NAME: weights.pb + config.pbtxt)");
  cli.AddFlag("--onnx", "FILE", "the ONNX file to write");
  cli.AddFlag("--weight-format", "P", "fixed16 | fp32: how the Gemm weights are stored (half the size, or exact); computation is fp32 either way", "fixed16");
  cli.AddFlag("--episode", "DIR", "also write a reference run of the exported policy in SearchEnv to DIR (for the onboard example)");
  cli.AddFlag("--episode-seed", "S", "first world seed of the reference run (default: seeds.eval_base)");
  cli.AddFlag("--episode-steps", "N", "steps of the reference run, over consecutive episodes", "512");
  cli.AddSwitch("--fp16", "weights: store the parameters in fp16 (models/ ships that form)");
  cli.AddRunConfigFlags();
  cli.AddLogLevelFlag();
  cli.AddUsageNote(
      "\ncommands:\n  weights IN OUT [--fp16]    the weights of a checkpoint (ckpt-*.pb) or weights file IN as a weights file OUT\n"
      "  info WEIGHTS               what a weights file holds: version, parameters and their precision, layout\n");
  if (!cli.ParseUnlessHelp(argc, argv)) return 0;
  SetupLogging("qs-export", cli.Get("--log-level"));
  if (!cli.positional().empty()) {
    const std::vector<std::string>& pos = cli.positional();
    if (pos[0] == "info") return DescribeWeights({pos.begin() + 1, pos.end()});
    if (pos[0] != "weights") throw ConfigError("unknown command '" + pos[0] + "' (the commands are weights and info; see --help)");
    return WriteWeights({pos.begin() + 1, pos.end()}, cli.GetSwitch("--fp16"));
  }
  if (cli.GetSwitch("--fp16")) throw ConfigError("--fp16: only with the weights command");
  if (!cli.Has("--policy")) throw ConfigError("--policy: required (a weights file or a model folder; see --help)");
  if (!cli.Has("--onnx")) throw ConfigError("--onnx: required (the file to write)");
  const std::string onnx_path = cli.Get("--onnx");
  const exporter::Precision precision = exporter::ParsePrecision("--weight-format", cli.Get("--weight-format"));
  CheckWritable("--onnx", onnx_path);
  const int steps = cli.GetInt("--episode-steps");
  RequireRange("--episode-steps", steps, 1, 100000);

  // The weights, and the run config that says which network they belong to.
  std::string weights = cli.Get("--policy");
  RunConfig cfg = cli.LoadRunConfig();
  if (fs::is_directory(weights)) {
    weights = cli.LoadModelFolder(weights, &cfg);
  } else if (!fs::is_regular_file(weights)) {
    throw ConfigError("--policy " + weights + ": neither a weights file nor a model folder");
  }
  ValidateRunConfig(cfg);
  nn::PolicyNet net(nn::FromProto(cfg.network()));
  uint64_t version = 0;
  try {
    version = nn::LoadWeightsProto(nn::LoadWeightsFile(weights), &net);
  } catch (const nn::LayoutError& e) {
    throw ConfigError("--policy " + weights + ": weights of a layout this run config's network does not have (network.*): " + e.what());
  }

  exporter::PolicyOnnxOptions options;
  options.network = cfg.network();
  options.env = cfg.env();
  options.precision = precision;
  options.weights_version = version;
  const onnx::ModelProto model = exporter::PolicyToOnnx(net, options);
  exporter::CheckOnnxModel(model);
  try {
    exporter::WriteOnnxFile(onnx_path, model);
  } catch (const IoError& e) {
    throw IoError("--onnx " + onnx_path + ": cannot be written (" + e.what() + ")");
  }
  std::printf("wrote %s: %.2f MB, %lld parameters, %s weights, layout hash 0x%016llx, version %llu\n",
              onnx_path.c_str(), static_cast<double>(fs::file_size(onnx_path)) / 1e6,
              static_cast<long long>(net.num_params()), exporter::PrecisionName(precision),
              static_cast<unsigned long long>(net.layout().Hash()), static_cast<unsigned long long>(version));

  if (cli.Has("--episode")) {
    // The reference acts with the weights as the file holds them, so that the onboard example
    // checks the runtime against our network computing the same function.
    exporter::RoundAsExported(net.layout(), precision, net.params());
    omp_set_num_threads(1);
    const uint64_t seed = cli.Has("--episode-seed") ? cli.GetU64("--episode-seed") : cfg.seeds().eval_base();
    const std::string dir = cli.Get("--episode");
    exporter::WriteReferenceEpisodes(dir, net.config(), exporter::RunReferenceEpisodes(&net, cfg, seed, steps));
    std::printf("wrote %s/: %d steps from world seed %llu (steps.csv and the images)\n", dir.c_str(), steps,
                static_cast<unsigned long long>(seed));
  }
  return 0;
}

}  // namespace
}  // namespace qs

int main(int argc, char** argv) { return qs::RunMain("qs-export", qs::Main, argc, argv); }
