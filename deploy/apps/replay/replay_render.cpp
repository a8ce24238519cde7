#include "deploy/apps/replay/replay_render.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>

#include "actor/env/observation.h"
#include "actor/tools/draw.h"
#include "actor/world/generate_world.h"
#include "common/error.h"
#include "common/rollout/rollout_chunk.h"
#include "learner/replay/rollout_files.h"

namespace qs {
namespace {

constexpr int kTile = 336;  // as qs-eval's video tiles: 4x the 84 px observations

struct StoredStep {
  int step = 0;  // within the episode, from the action vector's time-remaining entry
  int action = 0;
  float reward = 0;
  std::string images;  // [C, S, S] uint8: the images the run's network read (depth, local, global)
};

std::string Describe(const EpisodeRef& e) {
  return std::to_string(e.actor) + "/" + std::to_string(e.env) + "/" + std::to_string(e.episode);
}

cv::Mat Caption(const cv::Mat& row, const std::string& text) {
  cv::Mat frame(row.rows + 32, row.cols, CV_8UC3, cv::Scalar(255, 255, 255));
  row.copyTo(frame(cv::Rect(0, 32, row.cols, row.rows)));
  DrawLabel(&frame, text, cv::Point(8, 23), 0.65);
  return frame;
}

}  // namespace

EpisodeRef ParseEpisodeRef(const std::string& text) {
  EpisodeRef e;
  unsigned long long a = 0, v = 0, n = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%llu/%llu/%llu%c", &a, &v, &n, &tail) != 3 || text.find('-') != std::string::npos ||
      a > UINT32_MAX || v > UINT32_MAX)
    throw ConfigError("--episode = '" + text + "': expected ACTOR/ENV/EPISODE, e.g. 0/1/3 (see qs-replay stats --episodes)");
  e.actor = static_cast<uint32_t>(a);
  e.env = static_cast<uint32_t>(v);
  e.episode = n;
  return e;
}

namespace {

// What the files hold of one episode: its run's config, its summary (if stored) and its steps.
struct StoredEpisode {
  std::optional<RunConfig> run;  // the config of the file that holds the episode
  std::optional<EpisodeSummary> summary;
  std::map<int, StoredStep> steps;  // by step: replays or duplicates collapse
  int image_size = 0;
  ObservationInputs inputs;  // which images the steps hold (the run's observation switches)
};

// The steps of chunk c that belong to the episode (IoError naming the file if its shapes are off).
void TakeSteps(const RolloutChunk& c, const EpisodeRef& want, const RunConfig& file_run, const std::string& where,
               StoredEpisode* ep) {
  const int S = c.obs_size(), C = c.obs_channels(), V = c.action_vector_size();
  const size_t frame_bytes = static_cast<size_t>(C) * S * S;
  // The writer's CheckChunk made these consistent; a file from elsewhere is checked here.
  const ObservationInputs inputs = ObservationInputs::From(file_run.network());
  std::string frames;  // [L, C, S, S], decoded (stored chunks are kept as received: raw or zstd)
  // Sizes from the file's own run config bound what decoding may write.
  if (C != inputs.channels() || S != file_run.network().image_size() || c.num_steps() != file_run.ppo().seq_len() ||
      V <= kTimeRemaining || c.episode_ids_size() != c.num_steps() ||
      c.actions_size() != c.num_steps() || c.rewards_size() != c.num_steps() ||
      c.action_vectors_size() != V * c.num_steps())
    throw IoError(where + ": chunk " + std::to_string(c.chunk_index()) + " of actor " + std::to_string(c.actor_id()) +
                  " has inconsistent shapes");
  const ChunkProblem decoded = DecodeChunkObservations(c, &frames);
  if (decoded != ChunkProblem::kNone)
    throw IoError(where + ": chunk " + std::to_string(c.chunk_index()) + " of actor " + std::to_string(c.actor_id()) +
                  " has unreadable observations (" + ChunkProblemName(decoded) + ")");
  const int max_steps = file_run.env().max_steps();
  for (int t = 0; t < c.num_steps(); ++t) {
    if (c.episode_ids(t) != want.episode) continue;
    StoredStep st;
    st.step = static_cast<int>(std::lround(max_steps * (1.0 - c.action_vectors(t * V + kTimeRemaining))));
    st.action = c.actions(t);
    st.reward = c.rewards(t);
    st.images = frames.substr(frame_bytes * t, frame_bytes);
    ep->steps[st.step] = std::move(st);
    ep->image_size = S;
    ep->inputs = inputs;
    if (!ep->run) ep->run = file_run;
  }
}

StoredEpisode FindEpisode(const std::vector<std::string>& files, const EpisodeRef& want) {
  StoredEpisode ep;
  RolloutRecord record;
  for (const std::string& path : files) {
    RolloutFileReader file(path);
    RunConfig file_run;
    while (file.Next(&record)) {
      if (record.has_run()) file_run = record.run();
      if (record.has_episode()) {
        const EpisodeSummary& s = record.episode();
        if (s.actor_id() == want.actor && s.env_id() == want.env && s.episode_id() == want.episode) {
          ep.summary = s;
          ep.run = file_run;
        }
      }
      if (!record.has_chunk()) continue;
      const RolloutChunk& c = record.chunk();
      if (c.actor_id() != want.actor || c.env_id() != want.env) continue;
      TakeSteps(c, want, file_run, path + " at offset " + std::to_string(file.record_offset()), &ep);
    }
  }
  if (ep.steps.empty())
    throw IoError("episode " + Describe(want) + ": no stored step in the given files (qs-replay stats --episodes lists them)");
  return ep;
}

// The top-down panel: the world and the track up to step t, or a note when the world is unknown.
cv::Mat TopDown(const std::optional<World>& world, const std::vector<Pose>& poses, int t) {
  if (!world) {
    cv::Mat top(kTile, kTile, CV_8UC3, cv::Scalar(235, 235, 235));
    DrawLabel(&top, "no EpisodeSummary stored:", cv::Point(10, kTile / 2 - 10));
    DrawLabel(&top, "world and track unknown", cv::Point(10, kTile / 2 + 14));
    return top;
  }
  const double px_per_m = kTile / world->size_x;
  cv::Mat top = DrawWorldTopDown(*world, px_per_m);
  // poses[k] is the pose after k steps: the observation of step t was taken there.
  const size_t upto = std::min(poses.size(), static_cast<size_t>(t) + 1);
  if (upto > 0) DrawTrajectory(std::vector<Pose>(poses.begin(), poses.begin() + upto), px_per_m, world->size_y, &top);
  return FitSquare(top, kTile);
}

}  // namespace

RenderResult RenderEpisode(const RenderOptions& opt) {
  const EpisodeRef& want = opt.episode;
  const StoredEpisode ep = FindEpisode(opt.files, want);
  // The world, for the top-down panel: regenerated from the run's scenario and the seed.
  std::optional<World> world;
  std::vector<Pose> poses;
  if (ep.summary) {
    world = GenerateWorld(ep.run->scenario(), ep.summary->seed());
    for (const PoseSample& p : ep.summary->poses()) {
      Pose q;
      q.position = Eigen::Vector3f(p.x(), p.y(), p.z());
      q.yaw = p.yaw();
      poses.push_back(q);
    }
  }
  const float depth_max = ep.run->env().camera().depth_max();
  const int S = ep.image_size;
  std::vector<float> depth(static_cast<size_t>(S) * S);

  std::error_code ec;
  const auto parent = std::filesystem::path(opt.out).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  cv::VideoWriter video;
  RenderResult result;
  result.has_summary = ep.summary.has_value();
  result.first_step = ep.steps.begin()->first;
  result.last_step = ep.steps.rbegin()->first;
  for (const auto& [t, st] : ep.steps) {
    // The planes present, in image order; an image the run's network did not read (an ablation)
    // was never sent and is drawn as an empty tile.
    const uint8_t* plane[ObservationInputs::kImages] = {nullptr, nullptr, nullptr};
    const auto* next = reinterpret_cast<const uint8_t*>(st.images.data());
    for (int k = 0; k < ObservationInputs::kImages; ++k)
      if (ep.inputs.image[k]) plane[k] = next, next += S * S;
    const cv::Mat blank(kTile, kTile, CV_8UC3, cv::Scalar(40, 40, 40));
    cv::Mat d = blank.clone(), local = blank.clone(), global = blank.clone();
    if (plane[0]) {
      // uint8 depth is 0..255 = 0..depth_max metres (actor/env/observation.h): back to metres.
      for (size_t i = 0; i < depth.size(); ++i) depth[i] = plane[0][i] * (depth_max / 255.0f);
      d = FitSquare(DrawDepth(depth.data(), S, S, depth_max), kTile);
    }
    if (plane[1]) local = FitSquare(DrawObservationImage(plane[1], S, 1), kTile);
    if (plane[2]) global = FitSquare(DrawObservationImage(plane[2], S, 1), kTile);
    cv::Mat top = TopDown(world, poses, t);
    DrawLabel(&d, plane[0] ? "depth" : "depth (not read)", cv::Point(6, 20));
    DrawLabel(&local, plane[1] ? "local entropy map" : "local map (not read)", cv::Point(6, 20));
    DrawLabel(&global, plane[2] ? "global entropy map" : "global map (not read)", cv::Point(6, 20));
    DrawLabel(&top, "top-down track", cv::Point(6, 20));
    cv::Mat row;
    cv::hconcat(std::vector<cv::Mat>{d, local, global, top}, row);
    char caption[200];
    std::snprintf(caption, sizeof caption, "episode %s  t = %d  %s  reward %.3f", Describe(want).c_str(), t,
                  std::string(ActionName(st.action)).c_str(), st.reward);
    const cv::Mat frame = Caption(row, caption);
    if (!video.isOpened()) OpenMp4(&video, opt.out, opt.fps, frame.size());
    video.write(frame);
    ++result.frames;
  }
  video.release();
  return result;
}

}  // namespace qs
