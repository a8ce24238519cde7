// The Embree 3 scene of one world: every Solid (floor, ceiling, walls, blockers, boxes) as a
// triangle mesh. Built once per world and then only read: rtcIntersect* may be called on it from
// any number of threads at once. Move-only; owns its RTCScene.
#pragma once

#include <embree3/rtcore.h>

#include "actor/world/world.h"

namespace qs {

// The process-wide Embree device, created on first use (thread-safe). Errors from Embree are
// logged; creating the device failing is fatal (std::runtime_error).
RTCDevice EmbreeDevice();

class EmbreeScene {
 public:
  explicit EmbreeScene(const World& world);
  ~EmbreeScene();
  EmbreeScene(EmbreeScene&& other) noexcept;
  EmbreeScene& operator=(EmbreeScene&& other) noexcept;
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  RTCScene handle() const { return scene_; }
  int num_triangles() const { return num_triangles_; }

 private:
  RTCScene scene_ = nullptr;
  int num_triangles_ = 0;
};

// The 8 corners of a solid in world coordinates, in the order used for its 12 triangles.
void SolidCorners(const Solid& s, Eigen::Vector3f out[8]);

}  // namespace qs
