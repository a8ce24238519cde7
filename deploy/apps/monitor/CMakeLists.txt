# qs-monitor: a run's metrics, episodes and heartbeats, live or as JSON lines.
add_executable(qs-monitor qs_monitor.cpp)
target_link_libraries(qs-monitor PRIVATE qs_common)
