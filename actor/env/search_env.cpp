#include "actor/env/search_env.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "actor/world/generate_world.h"
#include "common/config/scenario.h"
#include "common/config/text_config.h"
#include "common/config/env_config.h"

namespace qs {

Pose ApplyAction(const Pose& pose, int action, const DroneConfig& drone) {
  constexpr float kTwoPi = 2.0f * std::numbers::pi_v<float>;
  const float yaw_step = drone.yaw_step_deg() * std::numbers::pi_v<float> / 180.0f;
  Pose next = pose;
  switch (action) {
    case kForward:
      next.position += drone.forward_step() * Eigen::Vector3f(std::cos(pose.yaw), std::sin(pose.yaw), 0.0f);
      break;
    case kUp: next.position.z() += drone.vertical_step(); break;
    case kDown: next.position.z() -= drone.vertical_step(); break;
    case kYawLeft: next.yaw = pose.yaw + yaw_step; break;
    case kYawRight: next.yaw = pose.yaw - yaw_step; break;
    case kNothing: break;
    default: throw std::invalid_argument("action " + std::to_string(action) + " is not in [0, 6)");
  }
  // Keep yaw in [0, 2 pi) so long episodes do not accumulate large angles.
  if (next.yaw < 0.0f) next.yaw += kTwoPi;
  if (next.yaw >= kTwoPi) next.yaw -= kTwoPi;
  return next;
}

SearchEnv::SearchEnv(const ScenarioConfig& scenario, const EnvConfig& env, const ObservationInputs& inputs)
    : scenario_(ResolveScenario(scenario)), env_(env), inputs_(inputs), camera_((ValidateEnv(env), env.camera())) {
  depth_.resize(camera_.num_pixels());
  preview_depth_.resize(camera_.num_pixels());
  obs_.Resize(env_.maps().size_px());
}

const Observation& SearchEnv::Reset(uint64_t seed) {
  world_ = GenerateWorld(scenario_, seed);
  scene_.emplace(world_);
  collision_.emplace(world_, env_.drone().radius());
  belief_.emplace(world_, env_.belief());
  if (!sensor_) sensor_.emplace(camera_, env_.belief());
  sensor_->SetWorld(world_, *belief_);
  if (!maps_) maps_.emplace(env_.maps(), world_.size_x, world_.size_y, env_.belief().cell_size());
  rng_.Seed(DeriveSeed(seed, /*stream=*/0x5e45));
  const double area = static_cast<double>(world_.size_x) * world_.size_y;
  alpha_ = belief_->num_observable() > 0 ? area / belief_->num_observable() : 0.0;
  pose_ = world_.start;
  rendered_pose_.reset();
  step_ = 0;
  done_ = false;
  Sense();
  belief_->Update(cells_);
  BuildObservation(-1, true);
  return obs_;
}

void SearchEnv::Sense() {
  // The world is static: an unchanged pose sees the same image again, so it is not re-rendered
  // (invalid actions and "nothing"). The cells are still observed again: z_t is collected at every
  // step.
  const bool same = rendered_pose_ && rendered_pose_->position == pose_.position && rendered_pose_->yaw == pose_.yaw;
  if (!same) {
    camera_.Render(*scene_, pose_, depth_.data());
    rendered_pose_ = pose_;
    ++renders_;
  }
  sensor_->Observe(depth_.data(), pose_, *belief_, rng_, &cells_);
}

StepResult SearchEnv::Step(int action) {
  if (done_) throw std::logic_error("SearchEnv::Step called on a finished episode; call Reset");
  const Pose next = ApplyAction(pose_, action, env_.drone());
  const bool moves = next.position != pose_.position;
  const bool invalid = moves && collision_->SweepHits(pose_.position, next.position);
  if (!invalid) pose_ = next;
  ++step_;
  Sense();
  const double mi = belief_->Update(cells_);
  BuildObservation(action, !invalid);

  StepResult r;
  r.observation = &obs_;
  r.info.mean_entropy = belief_->mean_entropy();
  r.info.mutual_information = mi;
  r.info.invalid = invalid;
  r.info.success = r.info.mean_entropy < env_.success_entropy();
  r.info.pose = pose_;
  r.info.step = step_;
  r.reward = static_cast<float>(alpha_ * mi - env_.reward().time_penalty() -
                                (invalid ? env_.reward().collision_penalty() : 0.0));
  r.terminated = r.info.success;
  r.truncated = !r.terminated && step_ >= env_.max_steps();
  done_ = r.terminated || r.truncated;
  return r;
}

SearchEnv::Preview SearchEnv::PreviewAction(int action) {
  if (done_) throw std::logic_error("SearchEnv::PreviewAction called on a finished episode");
  const Pose next = ApplyAction(pose_, action, env_.drone());
  Preview p;
  p.invalid = next.position != pose_.position && collision_->SweepHits(pose_.position, next.position);
  const Pose& seen = p.invalid ? pose_ : next;
  const float* depth = depth_.data();
  if (!(rendered_pose_ && rendered_pose_->position == seen.position && rendered_pose_->yaw == seen.yaw)) {
    camera_.Render(*scene_, seen, preview_depth_.data());
    depth = preview_depth_.data();
  }
  Rng rng = rng_;  // a copy: previewing must not change the env's noise stream
  std::vector<CellObservation> cells;
  sensor_->Observe(depth, seen, *belief_, rng, &cells);
  p.mutual_information = belief_->InformationGain(cells);
  return p;
}

void SearchEnv::BuildObservation(int prev_action, bool prev_valid) {
  const int s = obs_.size, pool = env_.camera().pool(), w = camera_.width();
  const float dmax = env_.camera().depth_max();
  const float scale = 255.0f / (dmax * pool * pool);
  const int depth_rows = inputs_.depth() ? s : 0;  // an ablated depth image is not pooled
  for (int y = 0; y < depth_rows; ++y) {
    for (int x = 0; x < s; ++x) {
      float sum = 0.0f;
      for (int dy = 0; dy < pool; ++dy) {
        const float* row = depth_.data() + (y * pool + dy) * w + x * pool;
        for (int dx = 0; dx < pool; ++dx) sum += std::min(row[dx], dmax);
      }
      obs_.depth[y * s + x] = static_cast<uint8_t>(sum * scale + 0.5f);
    }
  }
  maps_->Render(*belief_, pose_, inputs_.local_map() ? obs_.local_map.data() : nullptr,
                inputs_.global_map() ? obs_.global_map.data() : nullptr);
  auto& v = obs_.action_vector;
  v.fill(0.0f);
  v[prev_action >= 0 ? prev_action : kStartToken] = 1.0f;
  v[kPrevValid] = prev_valid ? 1.0f : 0.0f;
  v[kTimeRemaining] = static_cast<float>(env_.max_steps() - step_) / env_.max_steps();
}

}  // namespace qs
