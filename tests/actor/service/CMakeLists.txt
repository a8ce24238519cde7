qs_add_test(test_actor_service rollout_collector_test.cpp rollout_messages_test.cpp)
# qs_learner for the collector tests' GAE and minibatch checks of what the collector fills.
target_link_libraries(test_actor_service PRIVATE qs_actor_service qs_learner)
