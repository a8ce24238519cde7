// qs-bench <what> [options]: micro- and macro-benchmarks, JSON lines on stdout (docs/design.md §6).
#include <cstdio>
#include <cstring>
#include <exception>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "deploy/apps/bench/benches.h"

int main(int argc, char** argv) {
  const std::map<std::string, std::function<int(const std::vector<std::string>&)>> benches = {
      {"env", qs::bench::RunEnvBench},
      {"nn", qs::bench::RunNnBench},
      {"transport", qs::bench::RunTransportBench},
      {"train", qs::bench::RunTrainBench},
      {"codec", qs::bench::RunCodecBench},
      {"onnx", qs::bench::RunOnnxBench},
  };
  auto usage = [&] {
    std::fprintf(stderr, "usage: qs-bench <what> [options]   (qs-bench <what> --help for its options)\n  what:");
    for (const auto& [name, fn] : benches) std::fprintf(stderr, " %s", name.c_str());
    std::fprintf(stderr, "\n");
  };
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    usage();
    return argc < 2 ? 2 : 0;
  }
  const auto it = benches.find(argv[1]);
  if (it == benches.end()) {
    // One line, as every binary's bad command line (common/cli.h RunMain).
    std::string names;
    for (const auto& [name, fn] : benches) names += " " + name;
    std::fprintf(stderr, "qs-bench: unknown benchmark '%s' (one of:%s)\n", argv[1], names.c_str());
    return 2;
  }
  try {
    return it->second(std::vector<std::string>(argv + 2, argv + argc));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "qs-bench %s: %s\n", argv[1], e.what());
    return 1;
  }
}
