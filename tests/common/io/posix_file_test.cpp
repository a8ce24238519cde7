// Atomic whole-file writes and bounded whole-file reads.
#include "common/io/posix_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/error.h"
#include "common/io/temp_dir.h"

namespace qs::io {
namespace {

using io::TempDir;

TEST(PosixFileTest, WriteFileAtomicallyReplacesAndLeavesNoTemp) {
  TempDir dir;
  const std::string path = dir / "f.bin";
  WriteFileAtomically(path, "first");
  EXPECT_EQ(ReadFileToString(path, 100), "first");
  WriteFileAtomically(path, std::string("sec\0nd", 6));
  EXPECT_EQ(ReadFileToString(path, 100), std::string("sec\0nd", 6));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

TEST(PosixFileTest, FailedAtomicWriteLeavesTheOldFile) {
  TempDir dir;
  const std::string path = dir / "f.bin";
  WriteFileAtomically(path, "old");
  // The temporary cannot be created (its folder does not exist): the old file stays.
  EXPECT_THROW(WriteFileAtomically(path, "new", dir / "missing/f.tmp"), IoError);
  EXPECT_EQ(ReadFileToString(path, 100), "old");
  // The rename fails (the target is a non-empty folder): the temporary is cleaned up.
  std::filesystem::create_directories(dir / "d/x");
  EXPECT_THROW(WriteFileAtomically(dir / "d", "new", dir / "d.tmp"), IoError);
  EXPECT_FALSE(std::filesystem::exists(dir / "d.tmp"));
}

TEST(PosixFileTest, ReadFileToStringIsBoundedAndNamesTheFile) {
  TempDir dir;
  WriteFileAtomically(dir / "big", std::string(1000, 'x'));
  try {
    ReadFileToString(dir / "big", 999);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(dir / "big"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("1000 bytes"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ReadFileToString(dir / "big", 1000).size(), 1000u);
  EXPECT_THROW(ReadFileToString(dir / "none", 10), IoError);
  EXPECT_THROW(ReadFileToString(dir.path(), 10), IoError);  // a folder
}

TEST(PosixFileTest, WritableFileCountsBufferedAndLargeAppends) {
  TempDir dir;
  WritableFile f(dir / "w");
  f.Append("abc");
  f.Append(std::string(200000, 'y'));  // larger than the buffer: written through
  f.Append("z");
  EXPECT_EQ(f.size(), 200004u);
  f.Sync();
  f.Close();
  f.Close();
  EXPECT_THROW(f.Append("late"), IoError);
  const std::string s = ReadFileToString(dir / "w", 1 << 20);
  ASSERT_EQ(s.size(), 200004u);
  EXPECT_EQ(s.substr(0, 4), "abcy");
  EXPECT_EQ(s.back(), 'z');
}

}  // namespace
}  // namespace qs::io
