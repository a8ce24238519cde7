# Several real processes over loopback DDS. The binaries are found by path at compile time.
qs_add_test(test_integration train_over_dds_test.cpp)
target_link_libraries(test_integration PRIVATE qs_learner)
target_compile_definitions(test_integration PRIVATE QS_LEARNER_BIN="$<TARGET_FILE:qs-learner>"
                                                    QS_ACTOR_BIN="$<TARGET_FILE:qs-actor>"
                                                    QS_TRAIN_BIN="$<TARGET_FILE:qs-train>"
                                                    QS_MONITOR_BIN="$<TARGET_FILE:qs-monitor>")
add_dependencies(test_integration qs-learner qs-actor qs-train qs-monitor)
