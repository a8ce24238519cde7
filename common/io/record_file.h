// Record files: a sequence of length-delimited, checksummed records (the TFRecord framing, which
// TensorBoard event files also use, so one writer and one reader serve the rollout store and the
// event files).
//
//   offset 0        8            12               12+n           16+n
//          ┌────────┬────────────┬────────────────┬──────────────┐
//          │ n (u64 │ masked     │ data (n bytes) │ masked       │  next record ...
//          │ LE)    │ crc32c(n)  │                │ crc32c(data) │
//          └────────┴────────────┴────────────────┴──────────────┘
//   CRCs are stored little-endian, masked (common/io/crc32c.h); the length's CRC covers its 8 bytes.
//
// The length has its own CRC so that a reader can trust it before it reads (or allocates) n bytes,
// and so that after damage it can find the next record by scanning for a header whose CRC holds.
// See docs/storage.md.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/io/posix_file.h"

namespace qs::io {

constexpr size_t kRecordHeaderSize = 12;
constexpr size_t kRecordFooterSize = 4;
// Larger declared lengths are treated as corruption: no record this project writes comes near
// it (a 512-step rollout chunk is about 11 MB), and it bounds what a damaged file can make a reader
// allocate.
constexpr uint64_t kMaxRecordBytes = 256ull << 20;

// Appends the framed record to *out (for tests and for callers that build buffers themselves).
void AppendRecord(std::string_view data, std::string* out);

// Writes a record file.
//
// Records go to temp_path; Finish() fsyncs it and renames it to final_path (then fsyncs the
// folder), so a file under its final name is always complete, and a crash at any moment leaves at
// most a temp file whose complete records all read back (a reader reports its torn tail). When
// temp_path == final_path the file is written in place and Finish() only syncs and closes: that is
// for logs that others read while they grow (TensorBoard event files), where every complete
// record is valid and a crash loses at most the record being written.
//
// Write/Flush/Sync/Finish throw IoError naming the file (disk full, folder gone, ...); after one
// has thrown the writer must not be used except to be destroyed. Destroying an unfinished writer
// closes the temp file and leaves it under its temp name, as a crash would: nothing already
// written is deleted. Not thread-safe.
class RecordWriter {
 public:
  explicit RecordWriter(const std::string& final_path) : RecordWriter(final_path, final_path + ".tmp") {}
  // exclusive: fail if temp_path already exists rather than truncating it.
  RecordWriter(const std::string& final_path, const std::string& temp_path, bool exclusive = false);

  // Appends one record (buffered). data.size() <= kMaxRecordBytes, else IoError.
  void Write(std::string_view data);
  // Hands buffered records to the kernel: they survive a crash of this process and other
  // processes can read them.
  void Flush();
  // Flush + fdatasync: they survive a power cut.
  void Sync();
  // Sync, close, and (unless in place) rename to final_path and fsync the folder. Idempotent.
  void Finish();

  const std::string& final_path() const { return final_path_; }
  const std::string& temp_path() const { return temp_path_; }
  bool finished() const { return finished_; }
  uint64_t records() const { return records_; }
  // Bytes in the file so far, framing included (for rotating by size).
  uint64_t bytes() const { return file_.size(); }

 private:
  std::string final_path_, temp_path_;
  WritableFile file_;
  std::string frame_;  // reused header/footer scratch
  uint64_t records_ = 0;
  bool finished_ = false;
};

// A record the reader could not return, and how much of the file it skipped because of it.
struct RecordProblem {
  uint64_t offset = 0;         // where the damaged record (or unreadable bytes) begins
  uint64_t skipped_bytes = 0;  // up to the next good record, or the end of the file
  std::string reason;          // e.g. "data checksum mismatch", "truncated: ..."
};

// Reads a record file sequentially, as it was when opened (later appends are not seen).
//
// Damage never stops it: a record whose data CRC fails is skipped using its (CRC-checked) length;
// a bad header (CRC mismatch, length over max_record_bytes) makes it scan forward byte by byte
// for the next position where a whole record checks (header CRC, bounds and data CRC); a torn
// tail is skipped. Each is reported once in problems() with its offset. Memory stays bounded by
// a 1 MiB window plus the largest record actually present in the file. The constructor throws
// IoError if the file cannot be opened; Next throws IoError only on read errors. Not thread-safe.
class RecordReader {
 public:
  explicit RecordReader(const std::string& path, uint64_t max_record_bytes = kMaxRecordBytes);
  ~RecordReader();
  RecordReader(const RecordReader&) = delete;
  RecordReader& operator=(const RecordReader&) = delete;

  // The next good record into *record; false at the end of the file.
  bool Next(std::string* record);

  // Offset of the header of the record Next last returned.
  uint64_t record_offset() const { return record_offset_; }
  uint64_t file_size() const { return size_; }
  const std::vector<RecordProblem>& problems() const { return problems_; }
  const std::string& path() const { return path_; }

 private:
  enum class Check { kOk, kBadData, kBad };
  // Whether a whole record starts at off; on kOk and kBadData *len is its (trusted) length.
  Check CheckAt(uint64_t off, uint64_t* len, std::string* reason);
  // Pointer to bytes [off, off + n) of the file; requires off + n <= size_.
  const char* Peek(uint64_t off, size_t n);
  // First offset >= from where a whole good record starts, or size_.
  uint64_t Resync(uint64_t from);

  std::string path_;
  int fd_ = -1;
  uint64_t size_ = 0;
  uint64_t max_record_bytes_;
  uint64_t pos_ = 0;
  uint64_t record_offset_ = 0;
  std::string window_;
  uint64_t window_off_ = 0;
  std::vector<RecordProblem> problems_;
};

}  // namespace qs::io
