#include "actor/sim/embree_scene.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <mutex>
#include <stdexcept>
#include <utility>

namespace qs {
namespace {

void OnEmbreeError(void*, RTCError code, const char* message) {
  spdlog::error("embree error {}: {}", static_cast<int>(code), message ? message : "");
}

// Triangles of a box over SolidCorners' order (corner bit 0: +x, bit 1: +y, bit 2: +z),
// wound outwards (Embree does not cull, but consistent winding keeps normals meaningful).
constexpr unsigned kBoxTriangles[12][3] = {
    {0, 2, 1}, {1, 2, 3},  // -z
    {4, 5, 6}, {5, 7, 6},  // +z
    {0, 1, 4}, {1, 5, 4},  // -y
    {2, 6, 3}, {3, 6, 7},  // +y
    {0, 4, 2}, {2, 4, 6},  // -x
    {1, 3, 5}, {3, 7, 5},  // +x
};

}  // namespace

RTCDevice EmbreeDevice() {
  static std::once_flag once;
  static RTCDevice device = nullptr;
  std::call_once(once, [] {
    device = rtcNewDevice("verbose=0");
    if (device == nullptr) throw std::runtime_error("cannot create the Embree device");
    rtcSetDeviceErrorFunction(device, OnEmbreeError, nullptr);
  });
  return device;
}

void SolidCorners(const Solid& s, Eigen::Vector3f out[8]) {
  const float c = std::cos(s.yaw), sn = std::sin(s.yaw);
  for (int i = 0; i < 8; ++i) {
    const float lx = (i & 1) ? s.half.x() : -s.half.x();
    const float ly = (i & 2) ? s.half.y() : -s.half.y();
    const float lz = (i & 4) ? s.half.z() : -s.half.z();
    out[i] = s.center + Eigen::Vector3f(c * lx - sn * ly, sn * lx + c * ly, lz);
  }
}

EmbreeScene::EmbreeScene(const World& world) {
  RTCDevice device = EmbreeDevice();
  scene_ = rtcNewScene(device);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  // One mesh for all solids: fewer geometries, one BVH, faster traversal.
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  const size_t n = world.solids.size();
  auto* vertices = static_cast<float*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 8 * n));
  auto* indices = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), 12 * n));
  if (vertices == nullptr || indices == nullptr) throw std::runtime_error("Embree could not allocate geometry buffers");
  for (size_t s = 0; s < n; ++s) {
    Eigen::Vector3f corners[8];
    SolidCorners(world.solids[s], corners);
    for (int i = 0; i < 8; ++i) {
      for (int k = 0; k < 3; ++k) vertices[(8 * s + i) * 3 + k] = corners[i][k];
    }
    for (int t = 0; t < 12; ++t) {
      for (int k = 0; k < 3; ++k) indices[(12 * s + t) * 3 + k] = static_cast<unsigned>(8 * s + kBoxTriangles[t][k]);
    }
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene_, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(scene_);
  num_triangles_ = static_cast<int>(12 * n);
}

EmbreeScene::~EmbreeScene() {
  if (scene_ != nullptr) rtcReleaseScene(scene_);
}

EmbreeScene::EmbreeScene(EmbreeScene&& other) noexcept
    : scene_(std::exchange(other.scene_, nullptr)), num_triangles_(other.num_triangles_) {}

EmbreeScene& EmbreeScene::operator=(EmbreeScene&& other) noexcept {
  if (this != &other) {
    if (scene_ != nullptr) rtcReleaseScene(scene_);
    scene_ = std::exchange(other.scene_, nullptr);
    num_triangles_ = other.num_triangles_;
  }
  return *this;
}

}  // namespace qs
