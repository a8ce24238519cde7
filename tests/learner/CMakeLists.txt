qs_add_test(test_learner gae_test.cpp ppo_loss_test.cpp optim_test.cpp minibatch_test.cpp ppo_config_test.cpp
            ppo_updater_test.cpp memory_task_test.cpp)
target_link_libraries(test_learner PRIVATE qs_learner)
