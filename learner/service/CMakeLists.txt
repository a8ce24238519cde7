# The learner service and qs-learner.
target_sources(qs_learner PRIVATE learner_service.cpp side_input.cpp)
add_executable(qs-learner qs_learner.cpp)
# qs_actor for ValidateEnv / ResolveScenario: the learner checks what its actors will build.
target_link_libraries(qs-learner PRIVATE qs_learner qs_actor)
