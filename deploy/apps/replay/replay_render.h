// qs-replay render: one stored episode as an MP4 (docs/storage.md "qs-replay").
//
// An episode is identified by "A/E/N": actor id, env id (within the actor) and the episode id
// of RolloutChunk.episode_ids / EpisodeSummary.episode_id, which counts per (actor, env). That
// triple is unique within a run (actor ids must be distinct); `qs-replay stats --episodes` lists
// the ones a folder holds. Frames come from the chunks' uint8 observations (depth, local and
// global entropy maps, as the policy saw them); the top-down panel is the world regenerated from
// the run's scenario and the summary's seed, with the summary's poses as the track so far.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace qs {

struct EpisodeRef {
  uint32_t actor = 0, env = 0;
  uint64_t episode = 0;
};
// "A/E/N" -> EpisodeRef; ConfigError "--episode: ..." naming the expected form otherwise.
EpisodeRef ParseEpisodeRef(const std::string& text);

struct RenderOptions {
  std::vector<std::string> files;
  EpisodeRef episode;
  std::string out;   // .mp4 (OpenMp4: H.264 where OpenCV has it, as qs-eval's videos)
  double fps = 10;
};

struct RenderResult {
  int frames = 0;            // one per stored step
  int first_step = 0, last_step = 0;
  bool has_summary = false;  // without it the top-down panel has no world and no track
};

// IoError if the episode has no stored step in the files, or the video cannot be written.
RenderResult RenderEpisode(const RenderOptions& options);

}  // namespace qs
