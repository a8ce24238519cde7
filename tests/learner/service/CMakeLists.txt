# The learner service's parts, each in one process: chunk intake, run folder, metrics log,
# checkpointing.
qs_add_test(test_learner_service chunk_intake_test.cpp metrics_log_test.cpp run_checkpoints_test.cpp
            validation_results_test.cpp)
target_link_libraries(test_learner_service PRIVATE qs_learner)
