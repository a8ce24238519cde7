qs_add_test(test_common_nn layers_test.cpp policy_net_test.cpp weights_io_test.cpp bf16_test.cpp)
target_link_libraries(test_common_nn PRIVATE qs_common)
target_compile_definitions(test_common_nn PRIVATE QS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
