#include "common/config/env_config.h"

#include "common/config/text_config.h"

namespace qs {

void ValidateCamera(const CameraConfig& c) {
  RequireRange("env.camera.width", c.width(), 8, 4096);
  RequireRange("env.camera.height", c.height(), 8, 4096);
  RequireRange("env.camera.fov_deg", c.fov_deg(), 10.0f, 170.0f);
  RequireRange("env.camera.pitch_deg", c.pitch_deg(), -89.0f, 89.0f);
  RequireRange("env.camera.depth_max", c.depth_max(), 0.1f, 1000.0f);
  RequireRange("env.camera.pool", c.pool(), 1, 16);
  Require(c.width() % kCameraTile == 0, "env.camera.width", c.width(), "must be a multiple of 4 (packet tiles)");
  Require(c.height() % kCameraTile == 0, "env.camera.height", c.height(), "must be a multiple of 4 (packet tiles)");
  Require(c.width() % c.pool() == 0, "env.camera.width", c.width(), "must be a multiple of env.camera.pool");
  Require(c.height() % c.pool() == 0, "env.camera.height", c.height(), "must be a multiple of env.camera.pool");
}

void ValidateBelief(const BeliefConfig& c) {
  RequireRange("env.belief.cell_size", c.cell_size(), 0.01f, 2.0f);
  RequireRange("env.belief.l_occ", c.l_occ(), 1e-3f, 50.0f);
  RequireRange("env.belief.l_emp", c.l_emp(), -50.0f, -1e-3f);
  RequireRange("env.belief.ground_tolerance", c.ground_tolerance(), 1e-4f, 1.0f);
  RequireRange("env.belief.false_positive_rate", c.false_positive_rate(), 0.0f, 1.0f);
  RequireRange("env.belief.false_negative_rate", c.false_negative_rate(), 0.0f, 1.0f);
}

void ValidateMaps(const MapConfig& c) {
  RequireRange("env.maps.size_px", c.size_px(), 8, 1024);
  RequireRange("env.maps.local_extent", c.local_extent(), 0.5f, 100.0f);
}

void ValidateEnv(const EnvConfig& c) {
  ValidateCamera(c.camera());
  ValidateBelief(c.belief());
  ValidateMaps(c.maps());
  RequireRange("env.drone.radius", c.drone().radius(), 0.01f, 1.0f);
  RequireRange("env.drone.forward_step", c.drone().forward_step(), 0.01f, 2.0f);
  RequireRange("env.drone.vertical_step", c.drone().vertical_step(), 0.01f, 2.0f);
  RequireRange("env.drone.yaw_step_deg", c.drone().yaw_step_deg(), 0.1f, 180.0f);
  RequireRange("env.reward.time_penalty", c.reward().time_penalty(), 0.0f, 100.0f);
  RequireRange("env.reward.collision_penalty", c.reward().collision_penalty(), 0.0f, 100.0f);
  RequireRange("env.max_steps", c.max_steps(), 1, 1000000);
  RequireRange("env.success_entropy", c.success_entropy(), 0.0f, 1.0f);
  Require(c.camera().width() / c.camera().pool() == c.maps().size_px() &&
              c.camera().height() / c.camera().pool() == c.maps().size_px(),
          "env.camera.pool", c.camera().pool(), "camera size / pool must equal env.maps.size_px (one observation size)");
}

}  // namespace qs
