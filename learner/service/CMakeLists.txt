# The learner service and qs-learner.
target_sources(qs_learner PRIVATE learner_service.cpp)
add_executable(qs-learner qs_learner.cpp)
target_link_libraries(qs-learner PRIVATE qs_learner)
