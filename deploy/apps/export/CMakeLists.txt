# qs-export: a trained policy as an ONNX model of one env step (docs/deployment.md). The library
# holds the graph and its metadata, the reference episodes it is checked against (SearchEnv), and
# the exported model stepped by OpenCV's dnn (the second runtime, for the tests and qs-bench).
add_library(qs_export STATIC onnx_graph.cpp fixed16.cpp policy_onnx.cpp policy_metadata.cpp reference_episode.cpp
                             opencv_policy.cpp)
target_include_directories(qs_export PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qs_export PUBLIC qs_actor onnx opencv_dnn)
add_executable(qs-export qs_export.cpp)
target_link_libraries(qs-export PRIVATE qs_export qs_learner)  # qs_learner: the checkpoints of `weights`
