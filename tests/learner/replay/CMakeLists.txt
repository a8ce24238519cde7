# The rollout store and qs-replay (learner/replay): real files, a forked writer killed mid-file,
# a tiny tmpfs for disk full, and the qs-replay binary itself.
qs_add_test(test_replay rollout_store_test.cpp replay_stats_test.cpp)
target_link_libraries(test_replay PRIVATE qs_replay_render)
target_compile_definitions(test_replay PRIVATE QS_REPLAY_BIN="$<TARGET_FILE:qs-replay>")
add_dependencies(test_replay qs-replay)
