#include "learner/service/run_folder.h"

#include <filesystem>
#include <fstream>
#include <system_error>

#include "common/config/text_config.h"
#include "common/error.h"
#include "proto/config.pb.h"

namespace qs {

RunFolder RunFolder::Create(const std::string& dir, const RunConfig& cfg) {
  RunFolder f{dir};
  std::error_code ec;
  std::filesystem::create_directories(f.checkpoints(), ec);
  if (ec) throw IoError("cannot create " + f.checkpoints() + ": " + ec.message());
  std::ofstream out(f.config());
  out << ToTextConfig(cfg);
  if (!out) throw IoError("cannot write " + f.config());
  return f;
}

}  // namespace qs
