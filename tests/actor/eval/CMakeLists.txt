qs_add_test(test_actor_eval results_test.cpp runner_test.cpp cli_test.cpp behaviour_test.cpp trace_test.cpp pool_test.cpp)
target_link_libraries(test_actor_eval PRIVATE qs_actor_eval)
# The CLI tests run the real binary.
add_dependencies(test_actor_eval qs-eval)
target_compile_definitions(test_actor_eval PRIVATE QS_EVAL_BINARY="$<TARGET_FILE:qs-eval>")
