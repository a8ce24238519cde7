# Evaluation harness (thesis ch. 5): episode runner, result files, statistics tables, plots,
# episode media, and the qs-eval binary.
target_sources(qs_actor PRIVATE
  episode_record.cpp
  eval_policy.cpp
  runner.cpp
  results_io.cpp
  episode_media.cpp
  episode_behaviour.cpp
  episode_trace.cpp
  plots.cpp
  compare.cpp
  eval_command.cpp)
add_executable(qs-eval qs_eval.cpp)
target_link_libraries(qs-eval PRIVATE qs_actor)
