// Run presets (protobuf text format) and --set overrides, then the range checks that guard what
// is built from them. The first line of the input is one --set assignment, the rest the preset.
// Any ConfigError is fine; a crash, a hang or a huge allocation is not.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/config/run_config.h"
#include "common/config/text_config.h"
#include "common/error.h"
#include "proto/config.pb.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const size_t nl = input.find('\n');
  const std::string assignment = input.substr(0, nl);
  const std::string text = nl == std::string::npos ? "" : input.substr(nl + 1);
  qs::RunConfig cfg;
  try {
    qs::ParseTextConfig(text, "fuzz.pbtxt", &cfg);
    qs::ApplyOverride(assignment, &cfg);
    qs::ValidateRunConfig(cfg);
    (void)qs::ToTextConfig(cfg);
  } catch (const qs::ConfigError&) {
  }
  return 0;
}
