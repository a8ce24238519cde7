# Policy network: layers with forward/backward, PolicyNet, flat parameter store (docs/network.md;
# the contract: docs/design.md §3).
target_sources(qs_common PRIVATE
  tensor.cpp
  gemm.cpp
  precision.cpp
  bf16_gemm.cpp
  param_layout.cpp
  init.cpp
  linear.cpp
  relu.cpp
  concat.cpp
  conv2d.cpp
  lstm.cpp
  categorical.cpp
  mlp_head.cpp
  network_config.cpp
  policy_net.cpp
  weights_io.cpp)
