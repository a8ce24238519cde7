// A fresh folder under the system temp folder, removed with everything in it: a test's files, or
// qs-bench's scratch (a keystore, run folders). Hold the object for as long as anything uses the
// folder, a child process included.
#pragma once

#include <stdlib.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace qs::io {

class TempDir {
 public:
  TempDir() : TempDir(nullptr) {}
  // keep_if is asked when the object goes away: while it returns true the folder is left for a
  // look. Tests whose failure messages say "see <folder>" pass ::testing::Test::HasFailure.
  explicit TempDir(bool (*keep_if)()) : keep_if_(keep_if) {
    std::string pattern = (std::filesystem::temp_directory_path() / "qs-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    if (keep_if_ && keep_if_()) return;
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }

 private:
  bool (*keep_if_)() = nullptr;
  std::string path_;
};

}  // namespace qs::io
