// qs-replay stats: what a set of rollout files holds (docs/storage.md "qs-replay").
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "common/io/record_file.h"

namespace qs {

struct RolloutFileStats {
  std::string path;
  bool unfinished = false;  // still under its .tmp name
  uint64_t bytes = 0;
  uint64_t chunks = 0, episodes = 0;
  std::vector<io::RecordProblem> problems;  // damaged stretches, with offsets
};

// One episode (actor, env, episode id: the key of qs-replay render --episode A/E/N).
struct StoredEpisode {
  uint32_t actor = 0, env = 0;
  uint64_t episode = 0;
  uint64_t stored_steps = 0;  // steps of it in the files' chunks
  bool has_summary = false;   // its EpisodeSummary is in the files
  int32_t steps = 0;          // from the summary
  float episode_return = 0;
  bool success = false;
};

struct RolloutStats {
  std::vector<RolloutFileStats> files;
  std::set<std::string> runs;
  uint64_t chunks = 0, steps = 0, episodes = 0;
  std::set<uint64_t> policy_versions;
  std::set<uint32_t> actors;
  double return_sum = 0;
  uint64_t successes = 0;
  // Chunks whose (run, actor, env, chunk_index) appeared earlier in the files: a folder written
  // by one learner has none (each chunk is accepted once).
  uint64_t duplicate_chunks = 0;
  std::vector<StoredEpisode> episode_list;  // sorted by (actor, env, episode)
};

// Reads every file (ListRolloutFiles order). Damage is counted, not thrown; IoError only if a
// file cannot be opened or read.
RolloutStats ComputeRolloutStats(const std::vector<std::string>& files);

// For people: a few aligned lines, then each damaged record and unfinished file; with
// list_episodes one line per episode.
std::string RolloutStatsText(const RolloutStats& stats, bool list_episodes);
// For scripts: one JSON object (field names in docs/storage.md).
std::string RolloutStatsJson(const RolloutStats& stats, bool list_episodes);

}  // namespace qs
