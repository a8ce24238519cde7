// Small fabricated chunks and episodes for the rollout store tests: real protobuf messages of a
// chosen size, not valid training data (the store does not check content; the learner does).
#pragma once

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "proto/episode.pb.h"
#include "proto/rollout.pb.h"

namespace qs::testing {

inline RolloutChunk FakeChunk(uint32_t actor, uint32_t env, uint64_t index, uint64_t version, size_t obs_bytes,
                              int steps = 4) {
  RolloutChunk c;
  c.set_run_id("store-test");
  c.set_actor_id(actor);
  c.set_env_id(env);
  c.set_chunk_index(index);
  c.set_policy_version(version);
  c.set_num_steps(steps);
  std::string obs(obs_bytes, '\0');
  for (size_t i = 0; i < obs.size(); ++i) obs[i] = static_cast<char>((i * 131 + index * 7 + actor) & 0xff);
  c.set_observations(obs);
  for (int t = 0; t < steps; ++t) {
    c.add_episode_ids(index / 2);
    c.add_actions(t % 6);
    c.add_rewards(0.25f * t);
  }
  return c;
}

inline EpisodeSummary FakeEpisode(uint32_t actor, uint32_t env, uint64_t id, float ret, bool success) {
  EpisodeSummary s;
  s.set_run_id("store-test");
  s.set_actor_id(actor);
  s.set_env_id(env);
  s.set_episode_id(id);
  s.set_steps(8);
  s.set_episode_return(ret);
  s.set_success(success);
  return s;
}

// Every file in dir whose name ends with suffix, sorted.
inline std::vector<std::string> FilesEndingWith(const std::filesystem::path& dir, const std::string& suffix) {
  std::vector<std::string> out;
  if (!std::filesystem::exists(dir)) return out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.size() >= suffix.size() && n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0)
      out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace qs::testing
