# qs_learner: PPO (GAE, minibatches, losses), optimiser, checkpoints, the service,
# the rollout store; qs_replay: the learner-side parts of qs-replay (deploy/apps/replay has the tool).
add_library(qs_learner STATIC
  checkpoint_store.cpp
  optim/adam.cpp
  optim/grad_clip.cpp
  ppo/gae.cpp
  ppo/minibatch.cpp
  ppo/ppo_loss.cpp
  ppo/ppo_config.cpp
  ppo/ppo_updater.cpp
  ppo/return_scale.cpp)
target_include_directories(qs_learner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qs_learner PUBLIC qs_common)
add_subdirectory(service)
add_subdirectory(replay)
