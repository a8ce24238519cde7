#include "common/io/posix_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "common/error.h"

namespace qs::io {
namespace {

constexpr size_t kBufferSize = 64 * 1024;

std::string DirOf(const std::string& path) {
  const std::string parent = std::filesystem::path(path).parent_path().string();
  return parent.empty() ? "." : parent;
}

}  // namespace

void ThrowErrno(const std::string& what) { throw IoError(what + ": " + std::strerror(errno)); }

WritableFile::WritableFile(const std::string& path, bool exclusive) : path_(path) {
  const int flags = O_WRONLY | O_CREAT | O_CLOEXEC | (exclusive ? O_EXCL : O_TRUNC);
  fd_ = ::open(path.c_str(), flags, 0644);
  if (fd_ < 0) ThrowErrno("cannot create " + path);
  buf_.reserve(kBufferSize);
}

WritableFile::~WritableFile() {
  if (fd_ >= 0) {
    // Best effort: a destructor cannot report, and a caller that cares calls Close().
    if (!buf_.empty()) {
      try {
        WriteAll(buf_.data(), buf_.size());
      } catch (const IoError&) {
      }
    }
    ::close(fd_);
  }
}

void WritableFile::WriteAll(const char* data, size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd_, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      ThrowErrno("cannot write " + path_);
    }
    data += w;
    n -= static_cast<size_t>(w);
  }
}

void WritableFile::Append(std::string_view data) {
  if (fd_ < 0) throw IoError("cannot write " + path_ + ": already closed");
  size_ += data.size();
  if (buf_.size() + data.size() <= kBufferSize) {
    buf_.append(data);
    return;
  }
  Flush();
  if (data.size() < kBufferSize) {
    buf_.append(data);
  } else {
    WriteAll(data.data(), data.size());  // large appends skip the copy
  }
}

void WritableFile::Flush() {
  if (fd_ < 0) throw IoError("cannot write " + path_ + ": already closed");
  if (buf_.empty()) return;
  // Clear first: after a failed write the buffer's state on disk is unknown either way, and a
  // retry must not duplicate bytes that did land.
  std::string pending;
  pending.swap(buf_);
  buf_.reserve(kBufferSize);
  WriteAll(pending.data(), pending.size());
}

void WritableFile::Sync() {
  Flush();
  if (::fdatasync(fd_) != 0) ThrowErrno("cannot sync " + path_);
}

void WritableFile::Close() {
  if (fd_ < 0) return;
  Flush();
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) ThrowErrno("cannot close " + path_);
}

void SyncDir(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) ThrowErrno("cannot open folder " + dir);
  const int rc = ::fsync(fd);
  const int saved = errno;
  ::close(fd);
  errno = saved;
  if (rc != 0) ThrowErrno("cannot sync folder " + dir);
}

void RenameDurably(const std::string& from, const std::string& to) {
  if (std::rename(from.c_str(), to.c_str()) != 0) ThrowErrno("cannot rename " + from + " to " + to);
  SyncDir(DirOf(to));
}

void WriteFileAtomically(const std::string& path, std::string_view bytes, const std::string& temp_path) {
  const std::string tmp = temp_path.empty() ? path + ".tmp" : temp_path;
  try {
    WritableFile f(tmp);
    f.Append(bytes);
    f.Sync();
    f.Close();
    RenameDurably(tmp, path);
  } catch (const IoError&) {
    ::unlink(tmp.c_str());  // never leave a half-written temporary beside the good file
    throw;
  }
}

std::string ReadFileToString(const std::string& path, uint64_t max_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) ThrowErrno("cannot open " + path);
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat st;
  if (::fstat(fd, &st) != 0) ThrowErrno("cannot stat " + path);
  if (!S_ISREG(st.st_mode)) throw IoError(path + ": not a regular file");
  if (static_cast<uint64_t>(st.st_size) > max_bytes)
    throw IoError(path + ": " + std::to_string(st.st_size) + " bytes, more than the " + std::to_string(max_bytes) +
                  " allowed");
  std::string out(static_cast<size_t>(st.st_size), '\0');
  size_t got = 0;
  while (got < out.size()) {
    const ssize_t r = ::read(fd, out.data() + got, out.size() - got);
    if (r < 0) {
      if (errno == EINTR) continue;
      ThrowErrno("cannot read " + path);
    }
    if (r == 0) break;  // shrank while we read: return what is there
    got += static_cast<size_t>(r);
  }
  out.resize(got);
  return out;
}

}  // namespace qs::io
