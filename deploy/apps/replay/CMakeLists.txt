# qs-replay: stats, publish and record (learner/replay) and render, which regenerates the worlds
# and draws with the actor's tools, so it links both sides.
add_library(qs_replay_render STATIC replay_render.cpp)
target_include_directories(qs_replay_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qs_replay_render PUBLIC qs_replay qs_actor)
add_executable(qs-replay qs_replay.cpp)
target_link_libraries(qs-replay PRIVATE qs_replay_render)
