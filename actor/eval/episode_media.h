// Pictures of one evaluation episode: the trajectory figure of the thesis's Fig. 5.1 (top-down
// entropy map with the path so far, light to dark, at several times) and an MP4 video (OpenMp4
// in actor/tools/draw.h: H.264, or mp4v where OpenCV lacks it) with depth, the local and global
// egocentric maps and the top-down view side by side, one frame per step.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "actor/eval/runner.h"

namespace qs {

struct MediaOptions {
  std::string trajectory_png;  // empty: no figure
  std::string video_mp4;       // empty: no video
  std::string title;           // printed on the figure ("greedy, multi-room, seed 1")
  // Steps of the figure's panels as fractions of the budget (Fig. 5.1 has five panels).
  std::vector<double> snapshot_fractions = {0.0, 0.125, 0.25, 0.5, 1.0};
  double fps = 30.0;
};

// An EpisodeObserver that writes the figure and/or the video; IoError naming the file if OpenCV
// cannot open or write it. The video is written as the episode runs.
class EpisodeMedia final : public EpisodeObserver {
 public:
  explicit EpisodeMedia(MediaOptions options);
  void OnReset(const SearchEnv& env) override;
  void OnStep(const SearchEnv& env, int action, const StepResult& result) override;
  void OnEnd(const SearchEnv& env) override;

  // One video frame for the env's current state (exposed for tests).
  static cv::Mat VideoFrame(const SearchEnv& env, const std::vector<Pose>& poses, const std::string& caption);

 private:
  void Snapshot(const SearchEnv& env);
  void Frame(const SearchEnv& env, const std::string& caption);

  MediaOptions o_;
  std::vector<int> snapshot_steps_;
  std::vector<Pose> poses_;
  std::vector<cv::Mat> panels_;
  cv::VideoWriter video_;
  int step_ = 0;
};

}  // namespace qs
