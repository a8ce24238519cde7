#include "common/io/record_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "common/error.h"
#include "common/io/crc32c.h"

namespace qs::io {
namespace {

constexpr size_t kWindowBytes = 1 << 20;

void PutFixed32(char* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<char>((v >> (8 * i)) & 0xff);
}
void PutFixed64(char* p, uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<char>((v >> (8 * i)) & 0xff);
}
uint32_t GetFixed32(const char* p) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<uint8_t>(p[i]);
  return v;
}
uint64_t GetFixed64(const char* p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<uint8_t>(p[i]);
  return v;
}

void EncodeHeader(uint64_t n, char header[kRecordHeaderSize]) {
  PutFixed64(header, n);
  PutFixed32(header + 8, crc32c::Mask(crc32c::Value(header, 8)));
}

}  // namespace

void AppendRecord(std::string_view data, std::string* out) {
  char header[kRecordHeaderSize], footer[kRecordFooterSize];
  EncodeHeader(data.size(), header);
  PutFixed32(footer, crc32c::Mask(crc32c::Value(data.data(), data.size())));
  out->append(header, kRecordHeaderSize);
  out->append(data);
  out->append(footer, kRecordFooterSize);
}

RecordWriter::RecordWriter(const std::string& final_path, const std::string& temp_path, bool exclusive)
    : final_path_(final_path), temp_path_(temp_path), file_(temp_path, exclusive) {}

void RecordWriter::Write(std::string_view data) {
  if (finished_) throw IoError("cannot write " + final_path_ + ": already finished");
  if (data.size() > kMaxRecordBytes)
    throw IoError("cannot write a record of " + std::to_string(data.size()) + " bytes to " + temp_path_ +
                  ": more than the " + std::to_string(kMaxRecordBytes) + " a reader accepts");
  frame_.resize(kRecordHeaderSize);
  EncodeHeader(data.size(), frame_.data());
  file_.Append(frame_);
  file_.Append(data);
  frame_.resize(kRecordFooterSize);
  PutFixed32(frame_.data(), crc32c::Mask(crc32c::Value(data.data(), data.size())));
  file_.Append(frame_);
  ++records_;
}

void RecordWriter::Flush() { file_.Flush(); }

void RecordWriter::Sync() { file_.Sync(); }

void RecordWriter::Finish() {
  if (finished_) return;
  file_.Sync();
  file_.Close();
  if (temp_path_ != final_path_) RenameDurably(temp_path_, final_path_);
  finished_ = true;
}

RecordReader::RecordReader(const std::string& path, uint64_t max_record_bytes)
    : path_(path), max_record_bytes_(max_record_bytes) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) ThrowErrno("cannot open " + path);
  struct stat st;
  if (::fstat(fd_, &st) != 0) {
    const int saved = errno;
    ::close(fd_);
    errno = saved;
    ThrowErrno("cannot stat " + path);
  }
  size_ = static_cast<uint64_t>(st.st_size);
}

RecordReader::~RecordReader() {
  if (fd_ >= 0) ::close(fd_);
}

const char* RecordReader::Peek(uint64_t off, size_t n) {
  if (off >= window_off_ && off + n <= window_off_ + window_.size()) return window_.data() + (off - window_off_);
  const size_t want = static_cast<size_t>(std::min<uint64_t>(std::max(n, kWindowBytes), size_ - off));
  window_.resize(want);
  window_off_ = off;
  size_t got = 0;
  while (got < want) {
    const ssize_t r = ::pread(fd_, window_.data() + got, want - got, static_cast<off_t>(off + got));
    if (r < 0) {
      if (errno == EINTR) continue;
      window_.clear();
      ThrowErrno("cannot read " + path_);
    }
    if (r == 0) {  // the file shrank under us: the missing bytes read as zeros, and fail their CRC
      std::fill(window_.begin() + static_cast<std::ptrdiff_t>(got), window_.end(), '\0');
      break;
    }
    got += static_cast<size_t>(r);
  }
  // A window that grew to hold one large record goes back to its normal size afterwards.
  if (window_.capacity() > 2 * kWindowBytes && want <= kWindowBytes) window_.shrink_to_fit();
  return window_.data();
}

RecordReader::Check RecordReader::CheckAt(uint64_t off, uint64_t* len, std::string* reason) {
  const uint64_t left = size_ - off;
  if (left < kRecordHeaderSize) {
    if (reason) *reason = "truncated header: " + std::to_string(left) + " bytes at the end of the file";
    return Check::kBad;
  }
  const char* h = Peek(off, kRecordHeaderSize);
  const uint64_t n = GetFixed64(h);
  if (crc32c::Mask(crc32c::Value(h, 8)) != GetFixed32(h + 8)) {
    if (reason) *reason = "header checksum mismatch";
    return Check::kBad;
  }
  if (n > max_record_bytes_) {
    if (reason)
      *reason = "declared length " + std::to_string(n) + " exceeds the limit of " + std::to_string(max_record_bytes_);
    return Check::kBad;
  }
  if (left - kRecordHeaderSize < n + kRecordFooterSize) {
    if (reason)
      *reason = "truncated: declares " + std::to_string(n) + " data bytes, " +
                std::to_string(left - kRecordHeaderSize) + " bytes follow the header";
    return Check::kBad;
  }
  const char* d = Peek(off + kRecordHeaderSize, static_cast<size_t>(n) + kRecordFooterSize);
  *len = n;
  if (crc32c::Mask(crc32c::Value(d, static_cast<size_t>(n))) != GetFixed32(d + n)) {
    if (reason) *reason = "data checksum mismatch";
    return Check::kBadData;
  }
  return Check::kOk;
}

uint64_t RecordReader::Resync(uint64_t from) {
  uint64_t len = 0;
  for (uint64_t q = from; q + kRecordHeaderSize + kRecordFooterSize <= size_; ++q)
    if (CheckAt(q, &len, nullptr) == Check::kOk) return q;
  return size_;
}

bool RecordReader::Next(std::string* record) {
  while (pos_ < size_) {
    uint64_t len = 0;
    std::string reason;
    const Check c = CheckAt(pos_, &len, &reason);
    if (c == Check::kOk) {
      record->assign(Peek(pos_ + kRecordHeaderSize, static_cast<size_t>(len)), static_cast<size_t>(len));
      record_offset_ = pos_;
      pos_ += kRecordHeaderSize + len + kRecordFooterSize;
      return true;
    }
    // A data CRC failure behind a good header: the length is trustworthy, so skip exactly that
    // record (scanning inside its payload could only find false headers).
    const uint64_t next = c == Check::kBadData ? pos_ + kRecordHeaderSize + len + kRecordFooterSize : Resync(pos_ + 1);
    problems_.push_back({pos_, next - pos_, std::move(reason)});
    pos_ = next;
  }
  return false;
}

}  // namespace qs::io
