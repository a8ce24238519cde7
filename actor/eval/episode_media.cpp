#include "actor/eval/episode_media.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "actor/tools/draw.h"
#include "common/error.h"

namespace qs {
namespace {

constexpr double kPanelPxPerM = 40.0;  // figure panels: 400 px for the 10 m floor
constexpr int kTile = 336;             // video tiles: 2x the 168 px depth, 4x the 84 px maps

}  // namespace

EpisodeMedia::EpisodeMedia(MediaOptions options) : o_(std::move(options)) {}

void EpisodeMedia::OnReset(const SearchEnv& env) {
  const int budget = env.config().max_steps();
  snapshot_steps_.clear();
  for (double f : o_.snapshot_fractions) snapshot_steps_.push_back(std::clamp(static_cast<int>(std::lround(f * budget)), 0, budget));
  poses_ = {env.pose()};
  panels_.clear();
  step_ = 0;
  if (!o_.video_mp4.empty()) {
    const cv::Mat first = VideoFrame(env, poses_, "t = 0");
    OpenMp4(&video_, o_.video_mp4, o_.fps, first.size());
    video_.write(first);
  }
  Snapshot(env);
}

void EpisodeMedia::OnStep(const SearchEnv& env, int action, const StepResult& r) {
  ++step_;
  poses_.push_back(env.pose());
  if (video_.isOpened()) {
    char caption[160];
    std::snprintf(caption, sizeof caption, "t = %d  %s%s  H_mu = %.3f", step_, std::string(ActionName(action)).c_str(),
                  r.info.invalid ? " (invalid)" : "", r.info.mean_entropy);
    video_.write(VideoFrame(env, poses_, caption));
  }
  Snapshot(env);
}

void EpisodeMedia::Snapshot(const SearchEnv& env) {
  if (o_.trajectory_png.empty()) return;
  for (int s : snapshot_steps_) {
    if (s != step_) continue;
    cv::Mat panel = DrawEntropyTopDown(env.world(), env.belief(), kPanelPxPerM);
    DrawTrajectory(poses_, kPanelPxPerM, env.world().size_y, &panel);
    char text[96];
    std::snprintf(text, sizeof text, "t = %d   H_mu = %.3f", step_, env.belief().mean_entropy());
    DrawLabel(&panel, text, cv::Point(8, 22));
    panels_.push_back(panel);
    break;  // equal snapshot steps (tiny budgets) give one panel
  }
}

cv::Mat EpisodeMedia::VideoFrame(const SearchEnv& env, const std::vector<Pose>& poses, const std::string& caption) {
  const DepthCamera& cam = env.camera();
  const Observation& o = env.observation();
  cv::Mat depth = FitSquare(DrawDepth(env.depth().data(), cam.width(), cam.height(), env.config().camera().depth_max()), kTile);
  cv::Mat local = FitSquare(DrawObservationImage(o.local_map.data(), o.size, 1), kTile);
  cv::Mat global = FitSquare(DrawObservationImage(o.global_map.data(), o.size, 1), kTile);
  cv::Mat top = DrawEntropyTopDown(env.world(), env.belief(), kTile / env.world().size_x);
  DrawTrajectory(poses, kTile / env.world().size_x, env.world().size_y, &top);
  top = FitSquare(top, kTile);
  DrawLabel(&depth, "depth", cv::Point(6, 20));
  DrawLabel(&local, "local entropy map", cv::Point(6, 20));
  DrawLabel(&global, "global entropy map", cv::Point(6, 20));
  DrawLabel(&top, "top-down (privileged)", cv::Point(6, 20));
  cv::Mat row;
  cv::hconcat(std::vector<cv::Mat>{depth, local, global, top}, row);
  cv::Mat frame(row.rows + 32, row.cols, CV_8UC3, cv::Scalar(255, 255, 255));
  row.copyTo(frame(cv::Rect(0, 32, row.cols, row.rows)));
  DrawLabel(&frame, caption, cv::Point(8, 23), 0.65);
  return frame;
}

void EpisodeMedia::OnEnd(const SearchEnv& env) {
  if (video_.isOpened()) video_.release();
  if (o_.trajectory_png.empty() || panels_.empty()) return;
  std::vector<cv::Mat> parts;
  for (size_t i = 0; i < panels_.size(); ++i) {
    if (i) parts.emplace_back(panels_[i].rows, 12, CV_8UC3, cv::Scalar(255, 255, 255));
    parts.push_back(panels_[i]);
  }
  cv::Mat strip;
  cv::hconcat(parts, strip);
  cv::Mat fig(strip.rows + 36, strip.cols, CV_8UC3, cv::Scalar(255, 255, 255));
  strip.copyTo(fig(cv::Rect(0, 36, strip.cols, strip.rows)));
  DrawLabel(&fig, o_.title + "   (path light to dark = early to late; entropy light = 1 bit, dark = 0)", cv::Point(8, 25), 0.65);
  WritePng(o_.trajectory_png, fig);
}

}  // namespace qs
