# qs-bench: benchmarks for both roles, JSON lines.
add_executable(qs-bench main.cpp bench_cli.cpp env_bench.cpp nn_bench.cpp peak_loop.cpp transport_bench.cpp train_bench.cpp
                        codec_bench.cpp run_chunks.cpp onnx_bench.cpp)
target_include_directories(qs-bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(qs-bench PRIVATE qs_actor_service qs_learner qs_export)  # qs_export: qs-bench onnx
# qs-bench train starts qs-train (and through it qs-learner and qs-actor) from its own folder.
add_dependencies(qs-bench qs-train)
# nn's PyTorch baseline: the reference network's benchmark script (--torch-script overrides it).
target_compile_definitions(qs-bench PRIVATE QS_TORCH_BENCH_SCRIPT="${PROJECT_SOURCE_DIR}/tests/reference/bench_torch.py")
