qs_add_test(test_common_config config_test.cpp random_test.cpp)
target_link_libraries(test_common_config PRIVATE qs_common)
add_subdirectory(nn)
