# Mirrors learner/: ppo/ and optim/ beside the checkpoint store's and the training-level tests.
qs_add_test(test_learner ppo/gae_test.cpp ppo/ppo_loss_test.cpp ppo/minibatch_test.cpp ppo/ppo_config_test.cpp
            ppo/ppo_updater_test.cpp ppo/return_scale_test.cpp optim/optim_test.cpp memory_task_test.cpp
            golden_test.cpp checkpoint_store_test.cpp)
# The PPO tests take their experience from the production RolloutCollector (actor/service) over
# the memory task (cue_memory_env.h), as training does: the test binary sits above both roles.
target_link_libraries(test_learner PRIVATE qs_learner qs_actor_service)
# The golden file is found from the source tree wherever the binary runs.
target_compile_definitions(test_learner PRIVATE QS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Writes the reduced-width network for tests/reference/torch_reference.py (docs/network.md).
add_executable(qs_export_reference_weights ${PROJECT_SOURCE_DIR}/tests/reference/export_reference_weights.cpp)
target_include_directories(qs_export_reference_weights PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(qs_export_reference_weights PRIVATE qs_common)
add_subdirectory(replay)
add_subdirectory(service)
