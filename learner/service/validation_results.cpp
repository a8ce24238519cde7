#include "learner/service/validation_results.h"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>

#include "common/error.h"
#include "common/io/posix_file.h"

namespace qs {
namespace {

std::string FileName(uint64_t version) {
  char name[32];
  std::snprintf(name, sizeof name, "v%012llu.pb", static_cast<unsigned long long>(version));
  return name;
}

// The version in a name FileName made; nullopt for any other name (temporaries included).
std::optional<uint64_t> VersionOf(const std::string& name) {
  if (name.size() != 16 || name[0] != 'v' || name.compare(13, 3, ".pb") != 0) return std::nullopt;
  uint64_t v = 0;
  for (size_t i = 1; i < 13; ++i) {
    if (name[i] < '0' || name[i] > '9') return std::nullopt;
    v = v * 10 + static_cast<uint64_t>(name[i] - '0');
  }
  return v;
}

}  // namespace

void WriteValidationResult(const std::string& dir, const ValidationResult& result) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError("cannot create " + dir + ": " + ec.message());
  io::WriteFileAtomically(dir + "/" + FileName(result.policy_version()), result.SerializeAsString());
}

std::optional<ValidationResult> NewestValidationResult(const std::string& dir, uint64_t after) {
  std::error_code ec;
  std::optional<uint64_t> newest;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const auto v = VersionOf(entry.path().filename().string());
    if (v && *v > after && (!newest || *v > *newest)) newest = v;
  }
  if (!newest) return std::nullopt;
  const std::string path = dir + "/" + FileName(*newest);
  ValidationResult r;
  try {
    if (!r.ParseFromString(io::ReadFileToString(path, 1 << 20))) throw IoError(path + ": not a ValidationResult");
  } catch (const IoError& e) {
    spdlog::warn("validation result not reported: {}", e.what());
    return std::nullopt;
  }
  return r;
}

}  // namespace qs
