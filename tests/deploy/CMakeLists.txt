# qs-export (deploy/apps/export): the ONNX model in OpenCV's dnn against PolicyNet, the binaries and
# the onboard example (deploy/examples) on bad input.
qs_add_test(test_deploy_export apps/export/onnx_export_test.cpp apps/export/export_cli_test.cpp)
target_link_libraries(test_deploy_export PRIVATE qs_export qs_learner)
add_dependencies(test_deploy_export qs-export onboard_policy)
target_compile_definitions(test_deploy_export PRIVATE QS_EXPORT_BINARY="$<TARGET_FILE:qs-export>"
                                                      QS_ONBOARD_BINARY="$<TARGET_FILE:onboard_policy>")
# The shipped multi-room model at full size over 512 steps (a few seconds; models/multi-room).
qs_add_test(test_deploy_export_shipped apps/export/shipped_model_test.cpp)
target_link_libraries(test_deploy_export_shipped PRIVATE qs_export)
# deploy/apps/train: what qs-train decides before it starts the learner and the actors.
qs_add_test(test_deploy_train apps/train/launcher_test.cpp apps/train/validator_test.cpp apps/train/in_process_trainer_test.cpp)
target_link_libraries(test_deploy_train PRIVATE qs_train)
# deploy/analysis: qs-analysis's tests (pytest; the interpreter alone, not the Python module).
if(Python3_Interpreter_FOUND)
  add_subdirectory(analysis)
endif()
