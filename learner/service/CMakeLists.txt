# The learner service and qs-learner.
target_sources(qs_learner PRIVATE learner_service.cpp chunk_intake.cpp metrics_log.cpp run_folder.cpp run_checkpoints.cpp
                                  side_input.cpp validation_results.cpp)
add_executable(qs-learner qs_learner.cpp)
target_link_libraries(qs-learner PRIVATE qs_learner)
