# The onboard example: an exported policy stepped by OpenCV's dnn, linking nothing of ours
# (docs/deployment.md).
add_executable(onboard_policy onboard_policy.cpp)
target_link_libraries(onboard_policy PRIVATE opencv_core opencv_imgcodecs opencv_dnn)

# The raw DDS route to a run's metrics (docs/metrics.md): plain C on Cyclone's C API and the
# idlc-generated envelope (qs_envelope), nothing else of ours, so it shows what any other program
# needs. tests/integration/metrics_subscribers_test.sh runs it against a live run.
add_executable(metrics_subscriber metrics_subscriber.c)
set_target_properties(metrics_subscriber PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(metrics_subscriber PRIVATE qs_envelope CycloneDDS::ddsc)
