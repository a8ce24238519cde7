# The rollout store (in qs_learner: the learner records) and qs_replay, the parts of qs-replay
# that need only the learner's side: stats, publish, record. Rendering needs the actor's worlds
# and drawing, so it and the qs-replay binary sit above both, in deploy/apps/replay.
target_sources(qs_learner PRIVATE rollout_store.cpp rollout_files.cpp)
add_library(qs_replay STATIC replay_stats.cpp replay_publish.cpp replay_record.cpp)
target_include_directories(qs_replay PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qs_replay PUBLIC qs_learner)
