# Evaluation harness (thesis ch. 5): episode runner, result files, statistics tables, plots,
# episode media, and the qs-eval binary. A library of its own over qs_actor: the actor service
# acts and trains without any of it.
add_library(qs_actor_eval STATIC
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
target_include_directories(qs_actor_eval PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qs_actor_eval PUBLIC qs_actor)
add_executable(qs-eval qs_eval.cpp)
target_link_libraries(qs-eval PRIVATE qs_actor_eval)
