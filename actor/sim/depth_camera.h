// Pinhole depth camera mounted on the drone, pitched down from the body (thesis §4.2).
//
// A pixel holds z-depth: the distance from the camera centre to the hit point measured along the
// optical axis (what depth cameras and Unity's depth buffer report), in metres, row-major with
// row 0 at the top of the image. Pixels that hit nothing (impossible in a closed world) hold
// +infinity. The 3D point of pixel (u, v) is origin + depth * ray(u, v), where ray has unit
// component along the optical axis (see Frame::Ray), so range along the ray = depth * |ray|.
//
// Rays are traced as coherent 16-wide packets (4x4 pixel tiles) with Embree. Render sets
// flush-to-zero / denormals-are-zero on the calling thread, as Embree recommends.
// A DepthCamera is immutable after construction and may be shared by threads.
#pragma once

#include <Eigen/Core>

#include "actor/sim/embree_scene.h"
#include "actor/world/world.h"
#include "proto/env_config.pb.h"

namespace qs {

class DepthCamera {
 public:
  // The camera's world-frame basis for a drone pose.
  struct Frame {
    Eigen::Vector3f origin, forward, right, up;  // forward: optical axis; right, up: image axes
    float fx = 0, fy = 0, cx = 0, cy = 0;       // intrinsics in pixels
    // Ray through the centre of pixel (u, v), with forward-component exactly 1.
    Eigen::Vector3f Ray(int u, int v) const {
      return forward + ((u + 0.5f - cx) / fx) * right - ((v + 0.5f - cy) / fy) * up;
    }
  };

  // ConfigError if the camera fields are out of range (width/height multiples of 4 and of pool).
  explicit DepthCamera(const CameraConfig& cfg);

  int width() const { return width_; }
  int height() const { return height_; }
  int num_pixels() const { return width_ * height_; }
  float fov_rad() const { return fov_; }
  float vertical_fov_rad() const { return vfov_; }

  Frame FrameAt(const Pose& pose) const;

  // Writes width*height z-depths to out.
  void Render(const EmbreeScene& scene, const Pose& pose, float* out) const;

 private:
  int width_, height_;
  float fov_, vfov_, pitch_;
  float fx_, fy_;
};


}  // namespace qs
