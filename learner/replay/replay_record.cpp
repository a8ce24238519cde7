#include "learner/replay/replay_record.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <utility>
#include <vector>

#include "common/error.h"
#include "common/transport/reader.h"
#include "common/rollout/rollout_chunk.h"
#include "learner/replay/rollout_store.h"
#include "proto/episode.pb.h"

namespace qs {

RecordResult RecordRollouts(const RecordOptions& opt, Participant* participant) {
  using Clock = std::chrono::steady_clock;
  RecordResult result;
  Reader<RunConfig> run_reader(*participant, kRunTopic, opt.run, opt.transport);
  // Opened before the config arrives so that no chunk sent meanwhile is missed by this reader.
  Reader<RolloutChunk> chunk_reader(*participant, kRolloutTopic, opt.run, opt.transport);
  Reader<EpisodeSummary> episode_reader(*participant, kEpisodeTopic, opt.run, opt.transport);
  // On every way out, before the readers are deleted (Participant::StopReceiving says why).
  struct StopReceivingFirst {
    Participant* p;
    ~StopReceivingFirst() { p->StopReceiving(); }
  } stop_receiving_first{participant};

  std::vector<Received<RunConfig>> configs;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(opt.wait_s));
  spdlog::info("waiting for run '{}' (its config on qs/run)", opt.run);
  while (configs.empty()) {
    if (run_reader.Take(&configs, std::chrono::milliseconds(500), 1) == WaitResult::kShutdown) return result;
    if (configs.empty() && opt.wait_s > 0 && Clock::now() >= deadline)
      throw IoError("no config of run '" + opt.run + "' on qs/run within " + std::to_string(static_cast<int>(opt.wait_s)) +
                    " s (is its learner running, with the same --domain?)");
  }
  result.got_config = true;
  const RunConfig run = configs.back().message;
  RolloutStoreOptions store_options = StoreOptionsFor(run, opt.out_dir, "recorder");
  if (opt.rotate_mb > 0) store_options.rotate_bytes = static_cast<uint64_t>(opt.rotate_mb) << 20;
  RolloutStore store(std::move(store_options));
  RunConfig named = run;
  named.set_run_id(opt.run);
  const ChunkShape shape = ChunkShapeOf(named);
  spdlog::info("recording run '{}' to {}", opt.run, opt.out_dir);

  std::vector<Received<RolloutChunk>> chunks;
  std::vector<Received<EpisodeSummary>> episodes;
  std::string detail;
  while (true) {
    chunks.clear();
    const WaitResult w = chunk_reader.Take(&chunks, std::chrono::milliseconds(200), 16);
    for (const auto& c : chunks) {
      if (CheckChunk(c.message, shape, &detail) != ChunkProblem::kNone) {
        ++result.rejected;
        spdlog::debug("not recorded: chunk from {}: {}", c.source, detail);
        continue;
      }
      store.AddChunk(c.message);
    }
    chunk_reader.Recycle(&chunks);
    episodes.clear();
    episode_reader.TakeAvailable(&episodes, 256);
    for (const auto& e : episodes) {
      if (e.message.run_id() == opt.run) store.AddEpisode(e.message);
    }
    // A recorder that cannot write has nothing left to do (its caller reports status().error).
    if (w == WaitResult::kShutdown || !store.active()) break;
  }
  store.Finish();
  result.status = store.status();
  return result;
}

}  // namespace qs
