# Several real processes over loopback DDS. The binaries are found by path at compile time.
qs_add_test(test_integration train_over_dds_test.cpp)
target_link_libraries(test_integration PRIVATE qs_learner)
target_compile_definitions(test_integration PRIVATE QS_LEARNER_BIN="$<TARGET_FILE:qs-learner>"
                                                    QS_ACTOR_BIN="$<TARGET_FILE:qs-actor>"
                                                    QS_TRAIN_BIN="$<TARGET_FILE:qs-train>"
                                                    QS_MONITOR_BIN="$<TARGET_FILE:qs-monitor>")
add_dependencies(test_integration qs-learner qs-actor qs-train qs-monitor)

# Faults (stale chunks, no actors for 30 s) and garbage on every topic, against real processes.
qs_add_test(test_integration_faults faults_test.cpp hostile_input_test.cpp PROPERTIES LABELS integration TIMEOUT 300)
target_link_libraries(test_integration_faults PRIVATE qs_learner)
target_compile_definitions(test_integration_faults PRIVATE QS_LEARNER_BIN="$<TARGET_FILE:qs-learner>"
                                                           QS_ACTOR_BIN="$<TARGET_FILE:qs-actor>")
add_dependencies(test_integration_faults qs-learner qs-actor)

# Bad flags, values and config fields for every binary: exit != 0, one line naming the field.
qs_add_test(test_bad_command_line bad_command_line_test.cpp PROPERTIES LABELS integration TIMEOUT 300)
target_link_libraries(test_bad_command_line PRIVATE qs_common)
set(qs_cli_bins qs-learner qs-actor qs-train qs-monitor qs-eval qs-bench qs-render)
target_compile_definitions(test_bad_command_line PRIVATE QS_LEARNER_BIN="$<TARGET_FILE:qs-learner>"
  QS_ACTOR_BIN="$<TARGET_FILE:qs-actor>" QS_TRAIN_BIN="$<TARGET_FILE:qs-train>"
  QS_MONITOR_BIN="$<TARGET_FILE:qs-monitor>" QS_EVAL_BIN="$<TARGET_FILE:qs-eval>"
  QS_BENCH_BIN="$<TARGET_FILE:qs-bench>" QS_RENDER_BIN="$<TARGET_FILE:qs-render>"
  QS_KEYS_BIN="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/qs-keys")
if(TARGET qs-replay)
  target_compile_definitions(test_bad_command_line PRIVATE QS_REPLAY_BIN="$<TARGET_FILE:qs-replay>")
  list(APPEND qs_cli_bins qs-replay)
endif()
add_dependencies(test_bad_command_line ${qs_cli_bins})

# Several hosts on one machine: network namespaces joined through a bridge (root; skips
# otherwise), and two runs on one domain (loopback). About 17 s and 2 s on two loaded cores; the
# timeout covers the longest waits the tests allow before they fail.
qs_add_test(test_netns netns_test.cpp PROPERTIES LABELS integration TIMEOUT 240)
target_compile_definitions(test_netns PRIVATE QS_LEARNER_BIN="$<TARGET_FILE:qs-learner>" QS_ACTOR_BIN="$<TARGET_FILE:qs-actor>")
target_link_libraries(test_netns PRIVATE qs_learner)
add_dependencies(test_netns qs-learner qs-actor)
# DDS Security: qs-train --secure on loopback, and across the namespaces (root; skips otherwise)
# a plain run's wire as the reference, then a secured run with intruders (security_probe), a
# capture, a link cut and a resume. About 12 s and 35-50 s on two loaded cores.
add_executable(security_probe security_probe.cpp)
target_link_libraries(security_probe PRIVATE qs_common)
target_include_directories(security_probe PRIVATE ${PROJECT_SOURCE_DIR})
qs_add_test(test_security secure_train_test.cpp secure_netns_test.cpp PROPERTIES LABELS integration TIMEOUT 300)
target_compile_definitions(test_security PRIVATE QS_LEARNER_BIN="$<TARGET_FILE:qs-learner>"
  QS_ACTOR_BIN="$<TARGET_FILE:qs-actor>" QS_TRAIN_BIN="$<TARGET_FILE:qs-train>" QS_MONITOR_BIN="$<TARGET_FILE:qs-monitor>"
  QS_SECURITY_PROBE_BIN="$<TARGET_FILE:security_probe>" QS_KEYS_BIN="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/qs-keys")
target_link_libraries(test_security PRIVATE qs_common)
add_dependencies(test_security qs-learner qs-actor qs-train qs-monitor security_probe)
qs_add_test(test_run_isolation run_isolation_test.cpp PROPERTIES LABELS integration TIMEOUT 240)
target_compile_definitions(test_run_isolation PRIVATE QS_LEARNER_BIN="$<TARGET_FILE:qs-learner>" QS_ACTOR_BIN="$<TARGET_FILE:qs-actor>")
target_link_libraries(test_run_isolation PRIVATE qs_learner)
add_dependencies(test_run_isolation qs-learner qs-actor)

# The rollout store with real processes (record, stats, publish into a --from-replay learner,
# render, disk full) and kill -9 of the learner mid-update: 1-15 s each on two loaded cores.
qs_add_test(test_replay_integration replay_test.cpp learner_crash_test.cpp PROPERTIES LABELS integration TIMEOUT 240)
target_link_libraries(test_replay_integration PRIVATE qs_replay_render)
target_compile_definitions(test_replay_integration PRIVATE QS_LEARNER_BIN="$<TARGET_FILE:qs-learner>"
                                                           QS_ACTOR_BIN="$<TARGET_FILE:qs-actor>"
                                                           QS_REPLAY_BIN="$<TARGET_FILE:qs-replay>")
add_dependencies(test_replay_integration qs-learner qs-actor qs-replay)

# deploy/workflows/campaign.sh end to end on two tiny presets: train, evaluate, skip what is done, stop
# with SIGTERM and go on from the saved state with the run folders gone (about 1-2 min).
add_test(NAME Campaign.TrainsEvaluatesAndGoesOnFromItsResultsFolder
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/integration/campaign_test.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE_DIR:qs-train>)
set_tests_properties(Campaign.TrainsEvaluatesAndGoesOnFromItsResultsFolder PROPERTIES LABELS integration TIMEOUT 400)

# qs-analysis ablation-tables on a small study of real greedy and random evaluations: Tables 5.2-5.5
# beside the thesis's, the findings as their tests say, and the errors of an incomplete study.
add_test(NAME AblationTables.WritesTheThesisTablesAndChecksItsFindings
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/integration/ablation_tables_test.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE_DIR:qs-eval>)
set_tests_properties(AblationTables.WritesTheThesisTablesAndChecksItsFindings PROPERTIES LABELS integration TIMEOUT 240)

# qs-analysis compare-curves on made-up curves with known answers: windowed means, the training
# episode length (--lengths), a resumed run's repeated updates, the plot (a second).
add_test(NAME CompareCurves.MatchedStepMeansAndEpisodeLengths
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/integration/compare_curves_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(CompareCurves.MatchedStepMeansAndEpisodeLengths PROPERTIES LABELS integration TIMEOUT 60)

# deploy/workflows/ship-policy.sh on a tiny trained and evaluated policy folder: fp32 refused, records
# gzipped and still read by qs-eval compare, SVGs dropped, the 16 MB limit enforced.
add_test(NAME ShipPolicy.GzipsRecordsAndHoldsTheSizeLimit
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/integration/ship_policy_test.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE_DIR:qs-train>)
set_tests_properties(ShipPolicy.GzipsRecordsAndHoldsTheSizeLimit PROPERTIES LABELS integration TIMEOUT 240)

# qs-analysis world-calibration (the distance on made-up evaluations with known answers, real
# qs-eval runs read back) and qs-analysis flight-profile on a step trace of the random policy.
add_test(NAME WorldCalibration.DistanceKnownAnswersRealRunsAndFlightProfile
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/integration/world_calibration_test.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE_DIR:qs-eval>)
set_tests_properties(WorldCalibration.DistanceKnownAnswersRealRunsAndFlightProfile PROPERTIES LABELS integration TIMEOUT 240)

# qs-train --eval-every with real processes on a tiny preset: results in validation/, reported in
# metrics.jsonl, the best policy in best/; bad combinations refused (about 30 s).
add_test(NAME Validation.EvalEveryReportsEachResultAndKeepsTheBestPolicy
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/integration/eval_every_test.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE_DIR:qs-train>)
set_tests_properties(Validation.EvalEveryReportsEachResultAndKeepsTheBestPolicy PROPERTIES LABELS integration TIMEOUT 240)

# Every binary's and subcommand's --help: exit 0, and the shared vocabulary of the flag table.
add_test(NAME Help.EveryBinaryAnswersHelpWithTheSharedFlags
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/integration/help_test.sh $<TARGET_FILE_DIR:qs-train>)
set_tests_properties(Help.EveryBinaryAnswersHelpWithTheSharedFlags PROPERTIES LABELS integration TIMEOUT 120)

# The examples of docs/metrics.md against a live tiny run: the C subscriber's framed payloads
# decoded by protoc, the Python one's lines from qs-monitor --json; bad input (about 20 s).
add_test(NAME MetricsSubscribers.CAndPythonReadALiveRunsMetrics
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/integration/metrics_subscribers_test.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE_DIR:metrics_subscriber>)
set_tests_properties(MetricsSubscribers.CAndPythonReadALiveRunsMetrics PROPERTIES LABELS integration TIMEOUT 240)
