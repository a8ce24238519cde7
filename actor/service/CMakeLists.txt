# The actor side of training: acting in a BatchedEnv into RolloutBatches (shared with the
# in-process trainer) and the actor service (qs-actor). The batch and chunk types it fills are
# the common chunk contract (common/rollout).
add_library(qs_actor_service STATIC rollout_collector.cpp rollout_messages.cpp actor_service.cpp actor_input.cpp)
target_include_directories(qs_actor_service PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qs_actor_service PUBLIC qs_actor)
add_executable(qs-actor qs_actor.cpp)
target_link_libraries(qs-actor PRIVATE qs_actor_service)
