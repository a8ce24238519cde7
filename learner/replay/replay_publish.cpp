#include "learner/replay/replay_publish.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "common/error.h"
#include "common/transport/writer.h"
#include "learner/replay/rollout_files.h"

namespace qs {

PublishResult PublishRollouts(const PublishOptions& opt, Participant* participant) {
  using Clock = std::chrono::steady_clock;
  PublishResult result;
  Writer<RolloutChunk> writer(*participant, kRolloutTopic, opt.run, "replay", opt.transport);
  // qs/rollout is volatile: chunks written before a reader matches are lost, so wait for one.
  const auto wait_until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(opt.wait_s));
  while (!writer.WaitForReaders(1, std::chrono::milliseconds(500))) {
    if (participant->shutdown_requested()) {
      result.interrupted = true;
      return result;
    }
    if (Clock::now() >= wait_until)
      throw IoError("no reader of qs/rollout in run '" + opt.run + "' within " + std::to_string(static_cast<int>(opt.wait_s)) +
                    " s (start qs-learner --from-replay --run " + opt.run + " with the same --domain)");
  }
  spdlog::info("a reader of run '{}' matched; publishing {} files", opt.run, opt.files.size());
  const auto start = Clock::now();
  RolloutRecord record;
  for (const std::string& path : opt.files) {
    RolloutFileReader file(path);
    while (file.Next(&record)) {
      if (record.kind_case() != RolloutRecord::kChunk) continue;
      RolloutChunk* chunk = record.mutable_chunk();
      chunk->set_run_id(opt.run);
      if (opt.rate > 0) {
        const auto due = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(result.chunks / opt.rate));
        std::this_thread::sleep_until(due);
      }
      // Back-pressure as for an actor: Write returns false after write_timeout_ms of a full queue.
      while (!writer.Write(*chunk)) {
        if (participant->shutdown_requested()) {
          result.interrupted = true;
          return result;
        }
        if (writer.matched_readers() == 0) {
          result.reader_left = true;
          return result;
        }
      }
      ++result.chunks;
      result.steps += static_cast<uint64_t>(std::max(0, chunk->num_steps()));
      if (participant->shutdown_requested()) {
        result.interrupted = true;
        return result;
      }
      if (writer.matched_readers() == 0) {
        result.reader_left = true;
        return result;
      }
    }
    for (const auto& p : file.problems())
      spdlog::warn("{}: skipped damaged bytes at offset {} ({} bytes): {}", path, p.offset, p.skipped_bytes, p.reason);
    result.corrupt_records += file.problems().size();
  }
  // Everything written must reach the reader before this process (and its writer) goes.
  while (!writer.WaitForAcks(std::chrono::milliseconds(500))) {
    if (participant->shutdown_requested()) {
      result.interrupted = true;
      break;
    }
    if (writer.matched_readers() == 0) {
      result.reader_left = true;
      break;
    }
  }
  return result;
}

}  // namespace qs
