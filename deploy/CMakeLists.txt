# qs-bench: benchmarks for both roles (deploy/bench), JSON lines.
add_executable(qs-bench bench/main.cpp bench/env_bench.cpp bench/nn_bench.cpp bench/peak_loop.cpp bench/transport_bench.cpp bench/train_bench.cpp
                        bench/codec_bench.cpp bench/run_chunks.cpp bench/onnx_bench.cpp)
target_include_directories(qs-bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(qs-bench PRIVATE qs_actor_service qs_learner qs_export)  # qs_export: qs-bench onnx
# qs-bench train starts qs-train (and through it qs-learner and qs-actor) from its own folder.
add_dependencies(qs-bench qs-train)

# In-process training (envs + network + PPO in one process) and qs-train on top of it.
add_library(qs_train STATIC train/in_process_trainer.cpp train/launcher.cpp train/validator.cpp)
target_include_directories(qs_train PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qs_train PUBLIC qs_actor_service qs_learner)
add_executable(qs-train train/qs_train.cpp)
target_link_libraries(qs-train PRIVATE qs_train)
# qs-train starts these from its own folder.
add_dependencies(qs-train qs-learner qs-actor qs-eval)

# qs-monitor: a run's metrics, episodes and heartbeats, live or as JSON lines.
add_executable(qs-monitor monitor/qs_monitor.cpp)
target_link_libraries(qs-monitor PRIVATE qs_common)

add_subdirectory(replay)
add_subdirectory(export)
add_subdirectory(examples)

# qs-keys (a shell script over openssl) beside the binaries: qs-train --secure runs it from its
# own folder, as it does qs-learner and qs-actor.
configure_file(qs-keys ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/qs-keys COPYONLY)
