// The few POSIX file operations that durable files need, with every return code checked.
//
// Durability on Linux takes three steps that std::ofstream cannot express: write the data under a
// temporary name, fsync the file (so its bytes are on disk before its name is), rename it over the
// final name (atomic within one file system), then fsync the folder (so the rename itself
// survives a power cut). A reader therefore sees the old file or the new one, never part of one.
// Every failure throws IoError with one line naming the file and strerror(errno).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace qs::io {

// An append-only file opened for writing (created or truncated), with a user-space buffer so that
// many small appends cost one write(2). Owns its descriptor; closes it (without fsync, reporting
// nothing) on destruction if Close() was not called. Not thread-safe.
class WritableFile {
 public:
  // exclusive: fail (IoError) if path exists, instead of truncating it.
  explicit WritableFile(const std::string& path, bool exclusive = false);
  ~WritableFile();
  WritableFile(const WritableFile&) = delete;
  WritableFile& operator=(const WritableFile&) = delete;

  void Append(std::string_view data);
  // Hands the buffer to the kernel: the bytes survive this process crashing (not a power cut)
  // and other processes can read them.
  void Flush();
  // Flush, then fsync: the bytes survive a power cut.
  void Sync();
  // Flush and close. Idempotent.
  void Close();

  const std::string& path() const { return path_; }
  // Bytes appended so far (buffered ones included).
  uint64_t size() const { return size_; }

 private:
  void WriteAll(const char* data, size_t n);

  std::string path_;
  int fd_ = -1;
  std::string buf_;
  uint64_t size_ = 0;
};

// fsync on a folder, so that names created, renamed or removed in it are durable.
void SyncDir(const std::string& dir);
// rename(2) from -> to (replacing to), then SyncDir of to's folder.
void RenameDurably(const std::string& from, const std::string& to);
// Writes bytes to temp_path (default path + ".tmp"), fsyncs, renames it over path, fsyncs the
// folder. On failure the temporary file is removed and path is untouched.
void WriteFileAtomically(const std::string& path, std::string_view bytes, const std::string& temp_path = "");
// The whole file. IoError if it cannot be read or is larger than max_bytes (so that a corrupt or
// hostile file cannot make the caller allocate without bound).
std::string ReadFileToString(const std::string& path, uint64_t max_bytes);

// "<what>: <strerror(errno)>" as an IoError, for callers that make their own system calls.
[[noreturn]] void ThrowErrno(const std::string& what);

}  // namespace qs::io
