# qs-bench: benchmarks for both roles (deploy/bench), JSON lines.
add_executable(qs-bench bench/main.cpp bench/env_bench.cpp bench/nn_bench.cpp)
target_include_directories(qs-bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(qs-bench PRIVATE qs_actor qs_learner)
