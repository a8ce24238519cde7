# Several real processes over loopback DDS. The binaries are found by path at compile time.
qs_add_test(test_integration train_over_dds_test.cpp)
target_link_libraries(test_integration PRIVATE qs_learner)
target_compile_definitions(test_integration PRIVATE QS_LEARNER_BIN="$<TARGET_FILE:qs-learner>"
                                                    QS_ACTOR_BIN="$<TARGET_FILE:qs-actor>"
                                                    QS_TRAIN_BIN="$<TARGET_FILE:qs-train>"
                                                    QS_MONITOR_BIN="$<TARGET_FILE:qs-monitor>")
add_dependencies(test_integration qs-learner qs-actor qs-train qs-monitor)

# The rollout store with real processes (record, stats, publish into a --from-replay learner,
# render, disk full) and kill -9 of the learner mid-update. About half a minute each.
qs_add_test(test_replay_integration replay_test.cpp learner_crash_test.cpp)
target_link_libraries(test_replay_integration PRIVATE qs_replay)
target_compile_definitions(test_replay_integration PRIVATE QS_LEARNER_BIN="$<TARGET_FILE:qs-learner>"
                                                           QS_ACTOR_BIN="$<TARGET_FILE:qs-actor>"
                                                           QS_REPLAY_BIN="$<TARGET_FILE:qs-replay>")
add_dependencies(test_replay_integration qs-learner qs-actor qs-replay)
