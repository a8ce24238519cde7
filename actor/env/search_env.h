// SearchEnv: the target-search POMDP of the thesis, one episode at a time (EnvPool-like).
//
//   Reset(seed) generates the world of (scenario, seed), builds its Embree scene, starts a fresh
//   belief, takes the initial observation z_0 (updating the belief, no reward) and returns o_0.
//   Step(action) checks the move against the world (an invalid move is not executed), renders
//   depth, observes target cells, updates the belief and returns
//     reward = alpha * MI - p_t - p_c * [invalid],  alpha = A / n_o      (Eq. 3.2, 3.3)
//   terminated when H_mu < success_entropy (success), truncated after max_steps.
// Stepping a finished episode throws std::logic_error. References returned by Reset/Step stay
// valid until the next Reset/Step. Not thread-safe; distinct envs may run on distinct threads.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "actor/belief/belief_map.h"
#include "actor/belief/egocentric_maps.h"
#include "actor/belief/target_sensor.h"
#include "actor/env/env.h"
#include "actor/env/observation.h"
#include "actor/sim/collision.h"
#include "actor/sim/depth_camera.h"
#include "actor/sim/embree_scene.h"
#include "actor/world/world.h"
#include "common/random.h"
#include "proto/env_config.pb.h"

namespace qs {

// The pose an action leads to, ignoring obstacles.
Pose ApplyAction(const Pose& pose, int action, const DroneConfig& drone);

class SearchEnv : public Env {
 public:
  // ConfigError for a bad scenario or env config. Not copyable or movable (the sensor refers to
  // the camera); hold envs by unique_ptr. `inputs`: the images the policy reads; the others are
  // not computed (their planes in observation() stay 0). Depth is still rendered when its image
  // is off, since the target sensor observes the floor through it.
  SearchEnv(const ScenarioConfig& scenario, const EnvConfig& env, const ObservationInputs& inputs = {});
  SearchEnv(const SearchEnv&) = delete;
  SearchEnv& operator=(const SearchEnv&) = delete;

  const Observation& Reset(uint64_t seed) override;
  StepResult Step(int action) override;

  // What Step(action) would do, without changing anything: validity and the information gain of
  // the observation it would make (privileged: uses the true world). For the greedy baseline.
  struct Preview {
    bool invalid = false;
    double mutual_information = 0.0;
  };
  Preview PreviewAction(int action);

  const World& world() const { return world_; }
  const BeliefMap& belief() const { return *belief_; }
  const DepthCamera& camera() const { return camera_; }
  const CollisionWorld& collision() const { return *collision_; }
  const Pose& pose() const override { return pose_; }
  const Observation& observation() const override { return obs_; }
  // Full-resolution z-depth of the latest render, camera width x height.
  const std::vector<float>& depth() const { return depth_; }
  int step_count() const override { return step_; }
  // Depth images rendered since construction (steps that do not move reuse the last image).
  int64_t renders() const { return renders_; }
  bool done() const { return done_; }
  double alpha() const { return alpha_; }  // A / n_o
  const EnvConfig& config() const { return env_; }
  const ScenarioConfig& scenario() const { return scenario_; }

 private:
  void Sense();  // render at pose_ (unless unchanged), observe cells into cells_
  void BuildObservation(int prev_action, bool prev_valid);

  ScenarioConfig scenario_;
  EnvConfig env_;
  ObservationInputs inputs_;
  DepthCamera camera_;
  World world_;
  std::optional<EmbreeScene> scene_;
  std::optional<CollisionWorld> collision_;
  std::optional<BeliefMap> belief_;
  std::optional<TargetSensor> sensor_;
  std::optional<EgocentricMaps> maps_;
  Rng rng_{0};
  Pose pose_;
  std::optional<Pose> rendered_pose_;  // pose depth_ was rendered at
  int step_ = 0;
  int64_t renders_ = 0;
  bool done_ = true;
  double alpha_ = 0.0;
  std::vector<float> depth_;
  std::vector<float> preview_depth_;
  std::vector<CellObservation> cells_;
  Observation obs_;
};

}  // namespace qs
