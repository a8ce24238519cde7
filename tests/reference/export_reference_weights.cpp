// Writes the reduced-width PolicyNet the golden test uses (config and our initial parameters) for
// tests/reference/torch_reference.py, which builds the same network in PyTorch from it.
//   qs_export_reference_weights OUT.bin [sb3 | no-depth]
// sb3: the variant with a first head layer and a critic LSTM (ReferenceSb3Config); no-depth: that
// variant without its depth branch (ReferenceNoDepthConfig).
// See docs/network.md, "Regenerating the golden file".
#include <cstdio>
#include <cstring>
#include <vector>

#include "common/nn/policy_net.h"
#include "tests/common/nn/tensor_file.h"
#include "tests/reference/reference_config.h"

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0) {
      std::printf("usage: %s OUT.bin [sb3 | no-depth]\nWrites the reduced-width network's initial parameters for "
                  "tests/reference/torch_reference.py.\n", argv[0]);
      return 0;
    }
  }
  const char* variant = argc == 3 ? argv[2] : "";
  if (argc < 2 || argc > 3 || (argc == 3 && std::strcmp(variant, "sb3") != 0 && std::strcmp(variant, "no-depth") != 0)) {
    std::fprintf(stderr, "usage: %s OUT.bin [sb3 | no-depth]\n", argv[0]);
    return 2;
  }
  const qs::nn::PolicyNetConfig cfg = std::strcmp(variant, "sb3") == 0        ? qs::testing::ReferenceSb3Config()
                                      : std::strcmp(variant, "no-depth") == 0 ? qs::testing::ReferenceNoDepthConfig()
                                                                               : qs::testing::ReferenceConfig();
  qs::nn::PolicyNet net(cfg);
  const std::vector<int64_t> c = qs::testing::ConfigVector(cfg);
  qs::testing::TensorFileWriter w;
  w.Add<int64_t>("config", {static_cast<int64_t>(c.size())}, c.data());
  w.Add<float>("params", {net.num_params()}, net.params());
  w.Write(argv[1]);
  std::printf("wrote %lld parameters, layout hash %016llx, to %s\n", static_cast<long long>(net.num_params()),
              static_cast<unsigned long long>(net.layout().Hash()), argv[1]);
  return 0;
}
