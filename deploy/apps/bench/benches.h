// One entry point per benchmark family; each parses its own options and returns an exit code.
#pragma once

#include <string>
#include <vector>

namespace qs::bench {

int RunEnvBench(const std::vector<std::string>& args);  // env_bench.cpp
int RunNnBench(const std::vector<std::string>& args);   // nn_bench.cpp
int RunTransportBench(const std::vector<std::string>& args);  // transport_bench.cpp
int RunTrainBench(const std::vector<std::string>& args);      // train_bench.cpp
int RunCodecBench(const std::vector<std::string>& args);      // codec_bench.cpp
int RunOnnxBench(const std::vector<std::string>& args);       // onnx_bench.cpp

}  // namespace qs::bench
