// Record files: the byte format, round trips, finishing by rename, and every kind of damage a
// reader must survive (flipped bytes, torn tails, garbage headers with huge lengths).
#include "common/io/record_file.h"

#include <gtest/gtest.h>
#include <malloc.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/io/crc32c.h"
#include "common/random.h"
#include "common/io/temp_dir.h"

namespace qs::io {
namespace {

using io::TempDir;

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

struct ReadResult {
  std::vector<std::string> records;
  std::vector<uint64_t> offsets;
  std::vector<RecordProblem> problems;
};

// Bytes malloc has handed out, the large (mmapped) blocks included.
size_t HeapInUse() {
  const struct mallinfo2 mi = mallinfo2();
  return mi.uordblks + mi.hblkhd;
}

// heap_growth: the most the heap grew above its size at the start, sampled after every record.
ReadResult ReadAll(const std::string& path, uint64_t max_record = kMaxRecordBytes, size_t* heap_growth = nullptr) {
  const size_t heap_before = HeapInUse();
  size_t peak = heap_before;
  RecordReader reader(path, max_record);
  ReadResult r;
  std::string rec;
  while (reader.Next(&rec)) {
    peak = std::max(peak, HeapInUse());
    r.records.push_back(rec);
    r.offsets.push_back(reader.record_offset());
  }
  peak = std::max(peak, HeapInUse());
  r.problems = reader.problems();
  if (heap_growth) *heap_growth = peak - heap_before;
  return r;
}

// Records of varied sizes, including empty and larger than the reader's 1 MiB window.
std::vector<std::string> SampleRecords() {
  Rng rng(3);
  std::vector<std::string> out;
  for (size_t n : {5, 0, 100, 1, 3000, 70000, (1 << 20) + 123, 17}) {
    std::string s(n, '\0');
    for (auto& c : s) c = static_cast<char>(rng.NextU64());
    out.push_back(std::move(s));
  }
  return out;
}

std::string WriteSample(const TempDir& dir, const std::vector<std::string>& records) {
  const std::string path = dir / "sample.rec";
  RecordWriter w(path);
  for (const auto& r : records) w.Write(r);
  w.Finish();
  return path;
}

uint64_t OffsetOf(const std::vector<std::string>& records, size_t i) {
  uint64_t off = 0;
  for (size_t k = 0; k < i; ++k) off += kRecordHeaderSize + records[k].size() + kRecordFooterSize;
  return off;
}

TEST(RecordFileTest, ByteLayoutIsTfRecord) {
  std::string out;
  AppendRecord("abc", &out);
  ASSERT_EQ(out.size(), 12u + 3u + 4u);
  const std::string len_bytes("\x03\0\0\0\0\0\0\0", 8);
  EXPECT_EQ(out.substr(0, 8), len_bytes);
  auto le32 = [&](size_t at) {
    uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<uint8_t>(out[at + i]);
    return v;
  };
  EXPECT_EQ(le32(8), crc32c::Mask(crc32c::Value(len_bytes.data(), 8)));
  EXPECT_EQ(out.substr(12, 3), "abc");
  EXPECT_EQ(le32(15), crc32c::Mask(crc32c::Value("abc", 3)));
}

TEST(RecordFileTest, RoundTripThroughATempNameAndRename) {
  TempDir dir;
  const auto records = SampleRecords();
  const std::string path = dir / "a.rec";
  {
    RecordWriter w(path);
    EXPECT_EQ(w.temp_path(), path + ".tmp");
    for (const auto& r : records) w.Write(r);
    w.Flush();
    // Until Finish, nothing exists under the final name: a crash now cannot leave a file that
    // looks complete.
    EXPECT_FALSE(std::filesystem::exists(path));
    EXPECT_TRUE(std::filesystem::exists(path + ".tmp"));
    EXPECT_EQ(w.records(), records.size());
    EXPECT_EQ(w.bytes(), OffsetOf(records, records.size()));
    w.Finish();
    w.Finish();  // idempotent
    EXPECT_THROW(w.Write("late"), IoError);
  }
  EXPECT_TRUE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  const ReadResult r = ReadAll(path);
  EXPECT_EQ(r.records, records);
  EXPECT_TRUE(r.problems.empty());
  for (size_t i = 0; i < records.size(); ++i) EXPECT_EQ(r.offsets[i], OffsetOf(records, i));
  // Byte-identical to the in-memory framing.
  std::string expected;
  for (const auto& rec : records) AppendRecord(rec, &expected);
  EXPECT_EQ(ReadBytes(path), expected);
}

TEST(RecordFileTest, UnfinishedWriterLeavesItsTempFileReadable) {
  TempDir dir;
  const std::string path = dir / "b.rec";
  {
    RecordWriter w(path, dir / "b.partial");
    w.Write("one");
    w.Write("two");
  }  // destroyed without Finish, as in an exception path
  EXPECT_FALSE(std::filesystem::exists(path));
  const ReadResult r = ReadAll(dir / "b.partial");
  EXPECT_EQ(r.records, (std::vector<std::string>{"one", "two"}));
}

TEST(RecordFileTest, InPlaceWriterIsVisibleWhileItGrows) {
  TempDir dir;
  const std::string path = dir / "log.rec";
  RecordWriter w(path, path);
  w.Write("first");
  w.Flush();
  EXPECT_EQ(ReadAll(path).records, std::vector<std::string>{"first"});
  w.Write("second");
  w.Finish();
  EXPECT_EQ(ReadAll(path).records, (std::vector<std::string>{"first", "second"}));
}

TEST(RecordFileTest, ExclusiveWriterRefusesAnExistingFile) {
  TempDir dir;
  WriteBytes(dir / "x", "keep me");
  EXPECT_THROW(RecordWriter(dir / "y", dir / "x", /*exclusive=*/true), IoError);
  EXPECT_EQ(ReadBytes(dir / "x"), "keep me");
}

TEST(RecordFileTest, UnwritableFolderIsAnIoErrorNamingThePath) {
  try {
    RecordWriter w("/nonexistent-qs-folder/a.rec");
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-qs-folder/a.rec.tmp"), std::string::npos) << e.what();
  }
}

TEST(RecordFileTest, FlippedDataByteSkipsOnlyThatRecord) {
  TempDir dir;
  const auto records = SampleRecords();
  const std::string path = WriteSample(dir, records);
  std::string bytes = ReadBytes(path);
  const size_t victim = 4;  // the 3000-byte record in the middle
  const uint64_t off = OffsetOf(records, victim);
  bytes[off + kRecordHeaderSize + 1500] ^= 0x20;
  WriteBytes(path, bytes);

  const ReadResult r = ReadAll(path);
  std::vector<std::string> expected = records;
  expected.erase(expected.begin() + victim);
  EXPECT_EQ(r.records, expected);
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_EQ(r.problems[0].offset, off);
  EXPECT_EQ(r.problems[0].skipped_bytes, kRecordHeaderSize + records[victim].size() + kRecordFooterSize);
  EXPECT_EQ(r.problems[0].reason, "data checksum mismatch");
}

TEST(RecordFileTest, FlippedLengthByteResynchronisesAtTheNextRecord) {
  TempDir dir;
  const auto records = SampleRecords();
  const std::string path = WriteSample(dir, records);
  std::string bytes = ReadBytes(path);
  const size_t victim = 3;
  const uint64_t off = OffsetOf(records, victim);
  bytes[off + 1] ^= 0x01;  // the length no longer matches its CRC
  WriteBytes(path, bytes);

  const ReadResult r = ReadAll(path);
  std::vector<std::string> expected = records;
  expected.erase(expected.begin() + victim);
  EXPECT_EQ(r.records, expected);
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_EQ(r.problems[0].offset, off);
  EXPECT_EQ(r.problems[0].skipped_bytes, OffsetOf(records, victim + 1) - off);
  EXPECT_EQ(r.problems[0].reason, "header checksum mismatch");
  EXPECT_EQ(r.offsets[victim], OffsetOf(records, victim + 1));
}

TEST(RecordFileTest, TruncatedTailIsReportedAndEverythingBeforeItReads) {
  TempDir dir;
  const auto records = SampleRecords();
  const std::string path = WriteSample(dir, records);
  const std::string bytes = ReadBytes(path);
  const uint64_t last = OffsetOf(records, records.size() - 1);

  // Torn inside the last record's data.
  WriteBytes(path, bytes.substr(0, last + kRecordHeaderSize + 5));
  ReadResult r = ReadAll(path);
  EXPECT_EQ(r.records, std::vector<std::string>(records.begin(), records.end() - 1));
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_EQ(r.problems[0].offset, last);
  EXPECT_EQ(r.problems[0].skipped_bytes, kRecordHeaderSize + 5);
  EXPECT_NE(r.problems[0].reason.find("truncated"), std::string::npos) << r.problems[0].reason;

  // Torn inside the last record's header.
  WriteBytes(path, bytes.substr(0, last + 7));
  r = ReadAll(path);
  EXPECT_EQ(r.records.size(), records.size() - 1);
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_EQ(r.problems[0].offset, last);
  EXPECT_EQ(r.problems[0].reason, "truncated header: 7 bytes at the end of the file");
}

TEST(RecordFileTest, GarbageHeaderWithHugeLengthAllocatesNothingLarge) {
  TempDir dir;
  const std::string path = dir / "g.rec";
  std::string bytes;
  AppendRecord("before", &bytes);
  const uint64_t garbage_at = bytes.size();
  // A header that claims 2^62 bytes, with a *valid* length CRC, so only the cap can stop it.
  std::string big;
  const uint64_t huge = 1ull << 62;
  for (int i = 0; i < 8; ++i) big.push_back(static_cast<char>((huge >> (8 * i)) & 0xff));
  const uint32_t crc = crc32c::Mask(crc32c::Value(big.data(), 8));
  for (int i = 0; i < 4; ++i) big.push_back(static_cast<char>((crc >> (8 * i)) & 0xff));
  bytes += big + std::string(40, 'x');
  // And one that claims 300 MiB (over the 256 MiB cap).
  std::string big2;
  const uint64_t over = 300ull << 20;
  for (int i = 0; i < 8; ++i) big2.push_back(static_cast<char>((over >> (8 * i)) & 0xff));
  const uint32_t crc2 = crc32c::Mask(crc32c::Value(big2.data(), 8));
  for (int i = 0; i < 4; ++i) big2.push_back(static_cast<char>((crc2 >> (8 * i)) & 0xff));
  bytes += big2;
  const uint64_t after_at = bytes.size();
  AppendRecord("after", &bytes);
  WriteBytes(path, bytes);

  size_t growth = 0;
  const ReadResult r = ReadAll(path, kMaxRecordBytes, &growth);
  EXPECT_EQ(r.records, (std::vector<std::string>{"before", "after"}));
  // The reader's window is 1 MiB; anything near the declared sizes would be hundreds of MiB.
  EXPECT_LT(growth, 4u << 20);
  ASSERT_EQ(r.problems.size(), 1u);  // one damaged stretch, from the first bad header on
  EXPECT_EQ(r.problems[0].offset, garbage_at);
  EXPECT_EQ(r.problems[0].skipped_bytes, after_at - garbage_at);
  EXPECT_NE(r.problems[0].reason.find("exceeds the limit"), std::string::npos) << r.problems[0].reason;
}

TEST(RecordFileTest, LengthWithinTheCapButPastTheEndIsTruncationNotAnAllocation) {
  TempDir dir;
  const std::string path = dir / "t.rec";
  std::string bytes;
  AppendRecord("ok", &bytes);
  std::string h;
  const uint64_t n = 200ull << 20;  // under the cap, far past the end of the file
  for (int i = 0; i < 8; ++i) h.push_back(static_cast<char>((n >> (8 * i)) & 0xff));
  const uint32_t crc = crc32c::Mask(crc32c::Value(h.data(), 8));
  for (int i = 0; i < 4; ++i) h.push_back(static_cast<char>((crc >> (8 * i)) & 0xff));
  bytes += h + "short";
  WriteBytes(path, bytes);
  size_t growth = 0;
  const ReadResult r = ReadAll(path, kMaxRecordBytes, &growth);
  EXPECT_LT(growth, 4u << 20);
  EXPECT_EQ(r.records, std::vector<std::string>{"ok"});
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_NE(r.problems[0].reason.find("truncated: declares 209715200"), std::string::npos) << r.problems[0].reason;
}

TEST(RecordFileTest, RandomGarbageBetweenRecordsIsSkipped) {
  TempDir dir;
  const std::string path = dir / "r.rec";
  Rng rng(11);
  std::string bytes, junk(5000, '\0');
  for (auto& c : junk) c = static_cast<char>(rng.NextU64());
  AppendRecord("a", &bytes);
  const uint64_t junk_at = bytes.size();
  bytes += junk;
  AppendRecord("b", &bytes);
  bytes += junk.substr(0, 3);
  AppendRecord("c", &bytes);
  WriteBytes(path, bytes);
  const ReadResult r = ReadAll(path);
  EXPECT_EQ(r.records, (std::vector<std::string>{"a", "b", "c"}));
  ASSERT_EQ(r.problems.size(), 2u);
  EXPECT_EQ(r.problems[0].offset, junk_at);
  EXPECT_EQ(r.problems[0].skipped_bytes, junk.size());
  EXPECT_EQ(r.problems[1].skipped_bytes, 3u);
}

// Property: whatever bytes are damaged, every record whose own bytes are intact is returned, in
// order, and nothing that was not written is returned.
TEST(RecordFileTest, RandomDamageNeverLosesAnIntactRecord) {
  TempDir dir;
  const std::string path = dir / "fuzz.rec";
  Rng rng(2024);
  std::vector<std::string> records;
  std::string clean;
  for (int i = 0; i < 60; ++i) {
    std::string s(rng.Below(300), '\0');
    for (auto& c : s) c = static_cast<char>(rng.NextU64());
    AppendRecord(s, &clean);
    records.push_back(std::move(s));
  }
  for (int trial = 0; trial < 200; ++trial) {
    std::string bytes = clean;
    std::vector<bool> damaged(bytes.size(), false);
    const int flips = 1 + static_cast<int>(rng.Below(6));
    for (int f = 0; f < flips; ++f) {
      const size_t at = rng.Below(bytes.size());
      bytes[at] = static_cast<char>(bytes[at] ^ (1 + rng.Below(255)));
      damaged[at] = true;
    }
    size_t cut = bytes.size();
    if (rng.Bernoulli(0.3)) cut -= rng.Below(400);  // and sometimes a torn tail
    bytes.resize(cut);
    WriteBytes(path, bytes);

    std::vector<std::string> intact;
    bool any_bad = false;  // a record at least partly in the file, not intact
    uint64_t off = 0;
    for (const auto& r : records) {
      const uint64_t end = off + kRecordHeaderSize + r.size() + kRecordFooterSize;
      bool ok = end <= cut;
      for (uint64_t k = off; ok && k < end; ++k) ok = !damaged[k];
      if (ok) intact.push_back(r);
      if (!ok && off < cut) any_bad = true;
      off = end;
    }
    const ReadResult got = ReadAll(path);
    ASSERT_EQ(got.records, intact) << "trial " << trial;
    EXPECT_EQ(got.problems.empty(), !any_bad) << "trial " << trial;
  }
}

TEST(RecordFileTest, EmptyFileAndMissingFile) {
  TempDir dir;
  WriteBytes(dir / "empty", "");
  const ReadResult r = ReadAll(dir / "empty");
  EXPECT_TRUE(r.records.empty());
  EXPECT_TRUE(r.problems.empty());
  EXPECT_THROW(RecordReader(dir / "missing"), IoError);
}

TEST(RecordFileTest, ReaderCapIsConfigurable) {
  TempDir dir;
  const std::string path = WriteSample(dir, {"small", std::string(1000, 'z'), "tail"});
  const ReadResult r = ReadAll(path, /*max_record=*/100);
  EXPECT_EQ(r.records, (std::vector<std::string>{"small", "tail"}));
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_NE(r.problems[0].reason.find("exceeds the limit of 100"), std::string::npos);
}

}  // namespace
}  // namespace qs::io
