# The rollout store (in qs_learner: the learner records) and qs-replay (stats, publish, record,
# render; render draws with qs_actor's tools and regenerates worlds, hence its own library).
target_sources(qs_learner PRIVATE rollout_store.cpp rollout_files.cpp)
add_library(qs_replay STATIC replay_stats.cpp replay_publish.cpp replay_record.cpp replay_render.cpp)
target_include_directories(qs_replay PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qs_replay PUBLIC qs_learner qs_actor)
add_executable(qs-replay qs_replay.cpp)
target_link_libraries(qs-replay PRIVATE qs_replay)
