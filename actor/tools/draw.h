// Pictures of worlds, depth frames, entropy maps and trajectories (OpenCV), shared by qs-render,
// qs-eval's videos and qs-replay. Images are BGR cv::Mat; top-down views have north up (+y at
// the top), scale px_per_m.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <string>
#include <vector>

#include "actor/belief/belief_map.h"
#include "actor/world/world.h"

namespace qs {

// Top-down plan: floor, walls (black), doorway blockers (bottom: dark red, top: orange outline),
// boxes (grey), targets (red), start pose (green arrow).
cv::Mat DrawWorldTopDown(const World& world, double px_per_m);

// The belief's per-cell entropy (light = 1 bit, dark = 0, as in the thesis's figures),
// unobservable cells hatched blue, optionally with the world's solids outlined.
cv::Mat DrawEntropyTopDown(const World& world, const BeliefMap& belief, double px_per_m);

// Trajectory over a top-down image: a polyline coloured from light (early) to dark (late), and
// the final pose as an arrow.
void DrawTrajectory(const std::vector<Pose>& poses, double px_per_m, double world_height_m, cv::Mat* image);

// A z-depth frame (metres) as a colour image, near = bright, saturating at depth_max.
cv::Mat DrawDepth(const float* depth, int width, int height, float depth_max);

// A uint8 single-channel observation image (size x size) scaled up by factor, as BGR.
cv::Mat DrawObservationImage(const uint8_t* data, int size, int factor);

// Text in dark grey on a white halo, readable over any picture (captions of figures and frames).
void DrawLabel(cv::Mat* image, const std::string& text, cv::Point at, double scale = 0.55);

// image scaled to size x size with nearest-neighbour sampling, so small maps keep sharp pixels.
cv::Mat FitSquare(const cv::Mat& image, int size);

// Writes a PNG, creating parent folders; IoError naming the path if it cannot be written.
void WritePng(const std::string& path, const cv::Mat& image);

// Opens *video for an MP4 of frames of frame_size: H.264 (avc1, FFmpeg's libx264; about a fifth
// of mp4v's size for our frames) where this OpenCV has it, else MPEG-4 part 2 (mp4v). IoError
// naming the path if neither opens. The one way qs-eval and qs-replay start a video.
void OpenMp4(cv::VideoWriter* video, const std::string& path, double fps, cv::Size frame_size);

}  // namespace qs
