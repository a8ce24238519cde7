#include "actor/env/search_env.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "actor/env/batched_env.h"
#include "common/config/scenario.h"
#include "common/random.h"

namespace qs {
namespace {

EnvConfig DefaultEnv() { return EnvConfig(); }

TEST(SearchEnvTest, ResetGivesInitialObservation) {
  SearchEnv env(ScenarioPreset("multi-room"), DefaultEnv());
  const Observation& o = env.Reset(7);
  EXPECT_EQ(o.size, 84);
  EXPECT_EQ(o.depth.size(), 84u * 84u);
  EXPECT_EQ(o.local_map.size(), 84u * 84u);
  EXPECT_EQ(o.global_map.size(), 84u * 84u);
  const auto& v = o.action_vector;
  for (int a = 0; a < kNumActions; ++a) EXPECT_EQ(v[a], 0.0f);
  EXPECT_EQ(v[kStartToken], 1.0f);
  EXPECT_EQ(v[kPrevValid], 1.0f);
  EXPECT_EQ(v[kTimeRemaining], 1.0f);
  // z_0 was taken: some entropy is gone already, and the pose is the world's start pose.
  EXPECT_LT(env.belief().mean_entropy(), 1.0);
  EXPECT_GT(env.belief().mean_entropy(), 0.5);
  EXPECT_EQ(env.pose().position, env.world().start.position);
  EXPECT_FALSE(env.collision().SphereHits(env.pose().position));
  EXPECT_NEAR(env.alpha(), 100.0 / env.belief().num_observable(), 1e-12);
}

TEST(SearchEnvTest, DepthObservationIsPooledAndQuantised) {
  SearchEnv env(ScenarioPreset("single-room"), DefaultEnv());
  const Observation& o = env.Reset(3);
  const auto& d = env.depth();
  for (int y = 0; y < 84; y += 7) {
    for (int x = 0; x < 84; x += 5) {
      float sum = 0;
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) sum += std::min(d[(2 * y + dy) * 168 + 2 * x + dx], 10.0f);
      EXPECT_NEAR(o.depth[y * 84 + x], sum / 4 / 10.0f * 255.0f, 0.5f + 1e-3f);
    }
  }
}

TEST(SearchEnvTest, ActionsMoveThePoseAsSpecified) {
  const DroneConfig drone;
  Pose p;
  p.position = {5, 5, 1};
  p.yaw = 0.5f;
  const Pose f = ApplyAction(p, kForward, drone);
  EXPECT_NEAR((f.position - p.position).norm(), 0.2f, 1e-6f);
  EXPECT_NEAR(f.position.x() - 5, 0.2f * std::cos(0.5f), 1e-6f);
  EXPECT_NEAR(f.position.y() - 5, 0.2f * std::sin(0.5f), 1e-6f);
  EXPECT_EQ(f.position.z(), 1.0f);
  EXPECT_NEAR(ApplyAction(p, kUp, drone).position.z(), 1.2f, 1e-6f);
  EXPECT_NEAR(ApplyAction(p, kDown, drone).position.z(), 0.8f, 1e-6f);
  const float ten = 10.0f * std::numbers::pi_v<float> / 180;
  EXPECT_NEAR(ApplyAction(p, kYawLeft, drone).yaw, 0.5f + ten, 1e-6f);
  EXPECT_NEAR(ApplyAction(p, kYawRight, drone).yaw, 0.5f - ten, 1e-6f);
  p.yaw = 0.05f;
  EXPECT_NEAR(ApplyAction(p, kYawRight, drone).yaw, 0.05f - ten + 2 * std::numbers::pi_v<float>, 1e-5f);
  EXPECT_EQ(ApplyAction(p, kNothing, drone).position, p.position);
  EXPECT_THROW(ApplyAction(p, 6, drone), std::invalid_argument);
}

TEST(SearchEnvTest, InvalidActionsLeaveThePoseUnchangedAndArePenalised) {
  SearchEnv env(ScenarioPreset("single-room"), DefaultEnv());
  env.Reset(11);
  // Fly forward until something is in the way.
  int invalid_seen = 0;
  for (int t = 0; t < 200 && invalid_seen < 3; ++t) {
    const Pose before = env.pose();
    const StepResult r = env.Step(kForward);
    if (r.info.invalid) {
      ++invalid_seen;
      EXPECT_EQ(env.pose().position, before.position);
      EXPECT_EQ(env.pose().yaw, before.yaw);
      EXPECT_EQ(r.observation->action_vector[kPrevValid], 0.0f);
      EXPECT_EQ(r.observation->action_vector[kForward], 1.0f);
      EXPECT_NEAR(r.reward, env.alpha() * r.info.mutual_information - 0.05 - 0.1, 1e-5);
    } else {
      EXPECT_NEAR((env.pose().position - before.position).norm(), 0.2f, 1e-5f);
      EXPECT_NEAR(r.reward, env.alpha() * r.info.mutual_information - 0.05, 1e-5);
    }
    EXPECT_FALSE(env.collision().SphereHits(env.pose().position));
  }
  EXPECT_EQ(invalid_seen, 3) << "a 10 m room must stop a straight flight";
  // Down into the floor is invalid too.
  for (int t = 0; t < 20; ++t) env.Step(kDown);
  EXPECT_GT(env.pose().position.z(), 0.1f);
  EXPECT_TRUE(env.Step(kDown).info.invalid);
}

TEST(SearchEnvTest, RewardsAddUpToTheEntropyRemoved) {
  // Over any episode: sum_t (r_t + p_t + p_c [invalid]) = alpha (H_after_reset - H_T).
  SearchEnv env(ScenarioPreset("multi-room"), DefaultEnv());
  env.Reset(5);
  const double h0 = env.belief().total_entropy();
  Rng rng(1);
  double sum = 0;
  StepResult r;
  int steps = 0;
  do {
    r = env.Step(static_cast<int>(rng.Below(kNumActions)));
    sum += r.reward + 0.05 + (r.info.invalid ? 0.1 : 0.0);
    ++steps;
    EXPECT_NEAR(r.observation->action_vector[kTimeRemaining], (512.0f - steps) / 512.0f, 1e-6f);
  } while (!r.terminated && !r.truncated);
  EXPECT_EQ(steps, 512);
  EXPECT_TRUE(r.truncated);
  EXPECT_NEAR(sum, env.alpha() * (h0 - env.belief().total_entropy()), 1e-2);
  EXPECT_THROW(env.Step(kNothing), std::logic_error);
}

TEST(SearchEnvTest, RewardSumsToAreaWhenEntropyReachesZero) {
  // A small empty room, a sensor that settles a cell in one look, and a long budget: random
  // flight clears the map; the MI part of all rewards (z_0 included) then totals about A.
  ScenarioConfig sc;
  sc.set_n_rooms(1);
  sc.set_n_boxes(0);
  sc.set_floor_x(3.0f);
  sc.set_floor_y(3.0f);
  EnvConfig ec;
  ec.mutable_belief()->set_l_emp(-12.0f);
  ec.set_max_steps(20000);
  ec.set_success_entropy(0.001f);
  SearchEnv env(sc, ec);
  env.Reset(2);
  const double area = 9.0;
  const double h_before_reset = env.belief().num_observable();
  double mi_reward = env.alpha() * (h_before_reset - env.belief().total_entropy());  // z_0
  Rng rng(4);
  StepResult r;
  do {
    r = env.Step(static_cast<int>(rng.Below(kNumActions)));
    mi_reward += r.reward + 0.05 + (r.info.invalid ? 0.1 : 0.0);
  } while (!r.terminated && !r.truncated);
  ASSERT_TRUE(r.terminated) << "random flight did not clear a 3 m room in 20000 steps";
  EXPECT_TRUE(r.info.success);
  EXPECT_LT(r.info.mean_entropy, 0.001);
  EXPECT_NEAR(mi_reward, area, 0.001 * area + 1e-3);
}

TEST(SearchEnvTest, SameSeedSameEpisode) {
  SearchEnv a(ScenarioPreset("varying-doorway"), DefaultEnv());
  SearchEnv b(ScenarioPreset("varying-doorway"), DefaultEnv());
  a.Reset(99);
  b.Reset(99);
  Rng rng(8);
  for (int t = 0; t < 60; ++t) {
    const int action = static_cast<int>(rng.Below(kNumActions));
    const StepResult ra = a.Step(action), rb = b.Step(action);
    ASSERT_EQ(ra.reward, rb.reward);
    ASSERT_EQ(ra.observation->depth, rb.observation->depth);
    ASSERT_EQ(ra.observation->local_map, rb.observation->local_map);
    ASSERT_EQ(ra.observation->global_map, rb.observation->global_map);
  }
  SearchEnv c(ScenarioPreset("varying-doorway"), DefaultEnv());
  c.Reset(100);
  EXPECT_NE(c.observation().depth, a.observation().depth);
}

// An ablated run's envs skip the images its network does not read (NetworkConfig.use_*): those
// planes stay 0, while the images that are read, the rewards, the belief and the packed
// observation are the same as the full env's, step for step.
TEST(SearchEnvTest, SkippedImagesAreNotComputedAndChangeNothingElse) {
  ObservationInputs maps_only;
  maps_only.image[0] = false;
  ObservationInputs depth_only;
  depth_only.image[1] = depth_only.image[2] = false;
  SearchEnv full(ScenarioPreset("multi-room"), DefaultEnv());
  SearchEnv no_depth(ScenarioPreset("multi-room"), DefaultEnv(), maps_only);
  SearchEnv no_maps(ScenarioPreset("multi-room"), DefaultEnv(), depth_only);
  full.Reset(31);
  no_depth.Reset(31);
  no_maps.Reset(31);
  const std::vector<uint8_t> zeros(84 * 84, 0);
  Rng rng(9);
  for (int t = 0; t < 40; ++t) {
    const int action = static_cast<int>(rng.Below(kNumActions));
    const StepResult rf = full.Step(action), rd = no_depth.Step(action), rm = no_maps.Step(action);
    ASSERT_EQ(rf.reward, rd.reward);
    ASSERT_EQ(rf.reward, rm.reward);
    ASSERT_EQ(rf.info.mean_entropy, rd.info.mean_entropy);
    ASSERT_EQ(rd.observation->depth, zeros);
    ASSERT_EQ(rd.observation->local_map, rf.observation->local_map);
    ASSERT_EQ(rd.observation->global_map, rf.observation->global_map);
    ASSERT_EQ(rm.observation->depth, rf.observation->depth);
    ASSERT_EQ(rm.observation->local_map, zeros);
    ASSERT_EQ(rm.observation->global_map, zeros);
  }
  ASSERT_NE(full.observation().depth, zeros);  // the comparison above is not of empty images
  // Packing keeps only the planes read, in image order.
  std::vector<uint8_t> planes(2 * 84 * 84);
  std::vector<float> av(kActionVectorSize);
  PackObservation(full.observation(), maps_only, planes.data(), av.data());
  EXPECT_TRUE(std::equal(planes.begin(), planes.begin() + 84 * 84, full.observation().local_map.begin()));
  EXPECT_TRUE(std::equal(planes.begin() + 84 * 84, planes.end(), full.observation().global_map.begin()));
  EXPECT_TRUE(std::equal(av.begin(), av.end(), full.observation().action_vector.begin()));
}

TEST(SearchEnvTest, SuccessTerminates) {
  ScenarioConfig sc = ScenarioPreset("single-room");
  EnvConfig ec;
  ec.set_success_entropy(0.999f);  // any observation at all succeeds
  SearchEnv env(sc, ec);
  env.Reset(1);
  const StepResult r = env.Step(kNothing);
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
  EXPECT_TRUE(r.info.success);
  EXPECT_TRUE(env.done());
}

TEST(SearchEnvTest, PreviewPredictsStepWithoutChangingState) {
  SearchEnv env(ScenarioPreset("multi-room"), DefaultEnv());
  env.Reset(21);
  Rng rng(3);
  for (int t = 0; t < 40; ++t) {
    const int action = static_cast<int>(rng.Below(kNumActions));
    const double h = env.belief().total_entropy();
    const Pose pose = env.pose();
    const SearchEnv::Preview p = env.PreviewAction(action);
    EXPECT_EQ(env.belief().total_entropy(), h);
    EXPECT_EQ(env.pose().position, pose.position);
    const StepResult r = env.Step(action);
    EXPECT_EQ(p.invalid, r.info.invalid);
    EXPECT_NEAR(p.mutual_information, r.info.mutual_information, 1e-9);
  }
}

TEST(SearchEnvTest, BadEnvConfigNamesTheField) {
  auto message = [](const EnvConfig& ec) {
    try {
      SearchEnv env(ScenarioPreset("single-room"), ec);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EnvConfig ec;
  ec.mutable_camera()->set_pool(4);
  EXPECT_NE(message(ec).find("env.camera.pool"), std::string::npos);
  ec = EnvConfig();
  ec.set_max_steps(0);
  EXPECT_NE(message(ec).find("env.max_steps"), std::string::npos);
  ec = EnvConfig();
  ec.mutable_drone()->set_radius(-1);
  EXPECT_NE(message(ec).find("env.drone.radius"), std::string::npos);
  ec = EnvConfig();
  ec.mutable_belief()->set_l_occ(-1);
  EXPECT_NE(message(ec).find("env.belief.l_occ"), std::string::npos);
}

TEST(BatchedEnvTest, StepsInParallelAndResetsFinishedEpisodes) {
  EnvConfig ec;
  ec.set_max_steps(4);
  BatchedEnv batch(ScenarioPreset("multi-room"), ec, 3, /*seed_base=*/1000, /*num_threads=*/1);
  const auto first = batch.Reset();
  ASSERT_EQ(first.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(batch.current_seed(k), 1000u + k);
  // A serial env with the same seed and actions must match each batched env exactly.
  SearchEnv ref(ScenarioPreset("multi-room"), ec);
  ref.Reset(1001);
  for (int t = 0; t < 4; ++t) {
    const auto& rs = batch.Step({kYawLeft, kForward, kUp});
    const StepResult r = ref.Step(kForward);
    EXPECT_EQ(rs[1].reward, r.reward);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(rs[k].truncated, t == 3);
    if (t < 3) EXPECT_EQ(rs[1].observation->depth, r.observation->depth);
    if (t == 3) {
      // The episode's last observation survives the reset.
      EXPECT_EQ(batch.final_observation(1).depth, r.observation->depth);
      EXPECT_EQ(batch.final_observation(1).action_vector, r.observation->action_vector);
    }
  }
  // All three were reset to their second seeds: seed_base + k + 1 * K.
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(batch.current_seed(k), 1000u + k + 3);
    EXPECT_EQ(batch.env(k).step_count(), 0);
    EXPECT_EQ(batch.env(k).observation().action_vector[kStartToken], 1.0f);
  }
  EXPECT_THROW(batch.Step({0, 1}), std::invalid_argument);
}

}  // namespace
}  // namespace qs
