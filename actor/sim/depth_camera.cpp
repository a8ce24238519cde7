#include "actor/sim/depth_camera.h"

#include <pmmintrin.h>
#include <xmmintrin.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "common/config/text_config.h"
#include "common/config/env_config.h"

namespace qs {
namespace {

constexpr int kTile = 4;  // 4x4 pixels per 16-wide packet
constexpr float kDegToRad = std::numbers::pi_v<float> / 180.0f;

}  // namespace

DepthCamera::DepthCamera(const CameraConfig& cfg) {
  ValidateCamera(cfg);
  width_ = cfg.width();
  height_ = cfg.height();
  fov_ = cfg.fov_deg() * kDegToRad;
  pitch_ = cfg.pitch_deg() * kDegToRad;
  // Square pixels: the focal length is set by the horizontal field of view.
  fx_ = fy_ = 0.5f * width_ / std::tan(0.5f * fov_);
  vfov_ = 2.0f * std::atan(0.5f * height_ / fy_);
}

DepthCamera::Frame DepthCamera::FrameAt(const Pose& pose) const {
  const float cy = std::cos(pose.yaw), sy = std::sin(pose.yaw);
  const float cp = std::cos(pitch_), sp = std::sin(pitch_);
  Frame f;
  f.origin = pose.position;
  f.forward = Eigen::Vector3f(cy * cp, sy * cp, -sp);
  f.right = Eigen::Vector3f(sy, -cy, 0.0f);
  f.up = Eigen::Vector3f(cy * sp, sy * sp, cp);
  f.fx = fx_;
  f.fy = fy_;
  f.cx = 0.5f * width_;
  f.cy = 0.5f * height_;
  return f;
}

void DepthCamera::Render(const EmbreeScene& scene, const Pose& pose, float* out) const {
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  const Frame f = FrameAt(pose);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) int valid[16];
  for (int& v : valid) v = -1;
  alignas(64) RTCRayHit16 packet;
  constexpr float kInf = std::numeric_limits<float>::infinity();
  for (int ty = 0; ty < height_; ty += kTile) {
    for (int tx = 0; tx < width_; tx += kTile) {
      for (int k = 0; k < 16; ++k) {
        const int u = tx + (k & 3), v = ty + (k >> 2);
        const Eigen::Vector3f d = f.Ray(u, v);  // unnormalised: tfar is then z-depth
        packet.ray.org_x[k] = f.origin.x();
        packet.ray.org_y[k] = f.origin.y();
        packet.ray.org_z[k] = f.origin.z();
        packet.ray.dir_x[k] = d.x();
        packet.ray.dir_y[k] = d.y();
        packet.ray.dir_z[k] = d.z();
        packet.ray.tnear[k] = 0.0f;
        packet.ray.tfar[k] = kInf;
        packet.ray.time[k] = 0.0f;
        packet.ray.mask[k] = 0xFFFFFFFFu;
        packet.ray.id[k] = 0;
        packet.ray.flags[k] = 0;
        packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(valid, scene.handle(), &context, &packet);
      for (int k = 0; k < 16; ++k) {
        const int u = tx + (k & 3), v = ty + (k >> 2);
        out[v * width_ + u] = packet.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID ? kInf : packet.ray.tfar[k];
      }
    }
  }
}

}  // namespace qs
