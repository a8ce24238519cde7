# common/config (text configs, overrides, the one validation) beside the RNG.
qs_add_test(test_common_config config/text_config_test.cpp config/run_config_test.cpp random_test.cpp)
target_link_libraries(test_common_config PRIVATE qs_common)
qs_add_test(test_common_stats stats_test.cpp)
target_link_libraries(test_common_stats PRIVATE qs_common)
add_subdirectory(nn)
add_subdirectory(io)
add_subdirectory(transport)
# common/rollout, the chunk contract of both roles: batch row -> chunk -> batch row, byte-equal.
qs_add_test(test_common_rollout rollout/rollout_chunk_test.cpp)
target_link_libraries(test_common_rollout PRIVATE qs_common)
