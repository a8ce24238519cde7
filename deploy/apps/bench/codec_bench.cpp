// qs-bench codec: compressed observations (common/rollout/obs_codec.h) on the chunks of a real run.
//
//   qs-bench codec [--config F] [--set k=v]... [--policy FILE] [--envs K] [--batches N]
//                  [--level L] [--reps R] [--no-update]
//
// One actor's work on one thread, as qs-actor does it: a RolloutCollector over K envs of the
// config's scenario, acting with the given policy weights (e.g. models/multi-room/weights.pb with
// its config.pbtxt; without --weights, the initialised network), N batches of seq_len steps. Each
// batch's rows become chunks twice, raw and zstd at --level (default: the config's
// transport.zstd_level), and the zstd ones are decoded back into a batch row as the learner does.
// Figures, per env step:
//   chunk_bytes_per_step_{raw,zstd}  serialised RolloutChunk (what the wire and the store carry);
//   compression_ratio                raw / zstd chunk bytes;
//   actor_us_per_step                RolloutCollector::Collect (env steps + Act), the baseline;
//   encode_us_per_step, ratio        zstd encoding, and its share of the actor's time;
//   decode_us_per_step, ratio        decoding into the batch, and its share of the learner's
//                                    update time per env step (one PpoUpdater::Update of the
//                                    run's batch on all threads; --no-update skips it).
// Timings are medians over --reps passes over the same chunks (collection: over the batches).
#include <omp.h>

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/cli.h"
#include "common/config/run_config.h"
#include "common/config/text_config.h"
#include "common/nn/policy_net.h"
#include "common/random.h"
#include "common/rollout/rollout_chunk.h"
#include "deploy/apps/bench/bench_cli.h"
#include "deploy/apps/bench/benches.h"
#include "deploy/apps/bench/random_batch.h"
#include "deploy/apps/bench/report.h"
#include "deploy/apps/bench/run_chunks.h"
#include "learner/ppo/ppo_updater.h"

namespace qs::bench {

int RunCodecBench(const std::vector<std::string>& args) {
  CommandLine cli("qs-bench codec", "Raw against zstd chunks of a real run: bytes per env step, encode and decode cost.");
  cli.AddRunConfigFlags();
  cli.AddFlag("--policy", "FILE", "policy weights that act (PolicyWeights; unless given: the initialised network)");
  cli.AddFlag("--envs", "K", "envs of the one actor", "8");
  cli.AddFlag("--batches", "N", "batches of seq_len steps collected", "4");
  cli.AddFlag("--level", "L", "zstd level (default: the config's transport.zstd_level)");
  cli.AddFlag("--reps", "R", "passes over the chunks for the encode and decode timings", "3");
  cli.AddSwitch("--no-update", "skip the learner's update (the decode share is then not reported)");
  if (!ParseSubcommand(&cli, args)) return 0;
  const int envs = cli.GetInt("--envs"), batches = cli.GetInt("--batches"), reps = cli.GetInt("--reps");
  RequireRange("--envs", envs, 1, 256);
  RequireRange("--batches", batches, 1, 1000);
  RequireRange("--reps", reps, 1, 100);
  RunConfig cfg = cli.LoadRunConfig();
  if (cli.Has("--level")) cfg.mutable_transport()->set_zstd_level(cli.GetInt("--level"));
  cfg.mutable_transport()->set_obs_codec("zstd");
  ValidateRunConfig(cfg);
  const nn::PolicyNetConfig net_cfg = nn::FromProto(cfg.network());
  const int64_t L = cfg.ppo().seq_len();
  const ObsEncoding zstd = ObsEncodingOf(cfg.transport());

  omp_set_num_threads(1);  // one actor's core
  const CollectedRollouts run = CollectRollouts(cfg, cli.Has("--policy") ? cli.Get("--policy") : "", envs, batches);
  const std::vector<RolloutBatch>& collected = run.batches;
  const std::vector<double>& collect_us = run.collect_us_per_step;
  const double steps = static_cast<double>(batches) * envs * L;

  // Chunk sizes, raw and zstd; encode and decode timings over the same rows.
  double raw_bytes = 0, zstd_bytes = 0;
  std::vector<RolloutChunk> chunks;
  std::vector<double> encode_us, decode_us;
  RolloutBatch row;
  row.Allocate(1, L, L, net_cfg.image_size, net_cfg.action_vector_size, net_cfg.state_size(), net_cfg.inputs.channels());
  for (int r = 0; r < reps; ++r) {
    chunks.clear();
    double t0 = NowSeconds();
    for (const RolloutBatch& b : collected)
      for (int64_t e = 0; e < envs; ++e) ChunkFromBatchRow(b, e, zstd, &chunks.emplace_back());
    encode_us.push_back((NowSeconds() - t0) * 1e6 / steps);
    t0 = NowSeconds();
    for (const RolloutChunk& c : chunks)
      if (CopyChunkToBatchRow(c, 0, &row) != ChunkProblem::kNone) throw std::runtime_error("a zstd chunk did not decode");
    decode_us.push_back((NowSeconds() - t0) * 1e6 / steps);
  }
  for (const RolloutChunk& c : chunks) zstd_bytes += static_cast<double>(c.ByteSizeLong());
  RolloutChunk raw_chunk;
  for (const RolloutBatch& b : collected)
    for (int64_t e = 0; e < envs; ++e) {
      ChunkFromBatchRow(b, e, ObsEncoding{}, &raw_chunk);
      raw_bytes += static_cast<double>(raw_chunk.ByteSizeLong());
    }
  // Subtracting the raw encode (a copy) would flatter zstd; the encode figure is zstd's whole cost.
  const std::string extra = "\"scenario\": \"" + cfg.scenario().preset() + "\", \"level\": " +
                            std::to_string(zstd.level) + ", \"envs\": " + std::to_string(envs) + ", \"steps\": " +
                            std::to_string(static_cast<int64_t>(steps)) + ", \"weights\": \"" +
                            (cli.Has("--policy") ? cli.Get("--policy") : std::string("initial")) + "\"";
  const double actor_us = Median(collect_us), enc = Median(encode_us), dec = Median(decode_us);
  Print({"codec", "chunk_bytes_per_step_raw", "bytes", raw_bytes / steps, "", 0, 0, extra});
  Print({"codec", "chunk_bytes_per_step_zstd", "bytes", zstd_bytes / steps, "chunk_bytes_per_step_raw",
         zstd_bytes / raw_bytes, 0, extra});
  Print({"codec", "compression_ratio", "x", raw_bytes / zstd_bytes, "", 0, 0, extra});
  Print({"codec", "actor_us_per_step", "us", actor_us, "", 0, batches, extra});
  Print({"codec", "encode_us_per_step", "us", enc, "actor_us_per_step", enc / actor_us, reps, extra});

  if (cli.GetSwitch("--no-update")) {
    Print({"codec", "decode_us_per_step", "us", dec, "", 0, reps, extra});
    return 0;
  }
  omp_set_num_threads(omp_get_num_procs());
  nn::PolicyNet learner_net(net_cfg);
  PpoUpdater updater(cfg.ppo(), &learner_net);
  RolloutBatch batch;
  batch.Allocate(cfg.ppo().n_envs(), cfg.ppo().n_steps(), L, net_cfg.image_size, net_cfg.action_vector_size,
                 net_cfg.state_size(), net_cfg.inputs.channels());
  Rng rng(7);
  FillRandomBatch(&batch, rng);
  const UpdateStats s = updater.Update(batch);
  if (s.skipped) throw std::runtime_error("benchmark update skipped: " + s.skip_reason);
  const double update_us = s.seconds * 1e6 / batch.samples();
  Print({"codec", "learner_update_us_per_step", "us", update_us, "", 0, 1, extra});
  Print({"codec", "decode_us_per_step", "us", dec, "learner_update_us_per_step", dec / update_us, reps, extra});
  return 0;
}

}  // namespace qs::bench
