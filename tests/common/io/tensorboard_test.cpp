// TensorBoard event files parse back, with our reader and TensorBoard's field numbers, to the
// scalars written; the file name and first record are what TensorBoard looks for.
#include "common/io/tensorboard.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/io/record_file.h"
#include "proto/tensorboard.pb.h"
#include "common/io/temp_dir.h"

namespace qs::io {
namespace {

using io::TempDir;

std::vector<tb::Event> ReadEvents(const std::string& path, std::vector<RecordProblem>* problems = nullptr) {
  RecordReader reader(path);
  std::vector<tb::Event> out;
  std::string rec;
  while (reader.Next(&rec)) {
    tb::Event e;
    EXPECT_TRUE(e.ParseFromString(rec)) << "record at " << reader.record_offset();
    out.push_back(e);
  }
  if (problems) *problems = reader.problems();
  return out;
}

std::string HostName() {
  char buf[256] = {};
  ::gethostname(buf, sizeof buf - 1);
  return buf;
}

TEST(TensorBoardTest, ScalarsParseBack) {
  TempDir dir;
  const std::string tbdir = dir / "runs/r1/tb";  // created with its parents
  std::string path;
  {
    TensorBoardWriter w(tbdir);
    path = w.path();
    w.AddScalar("train/loss", 1, 0.5f, 1000.25);
    w.AddScalar("train/loss", 2, 0.25f);
    w.AddScalars(3, {{"train/kl", 0.01f}, {"episode/return", -3.5f}}, 1002.0);
    // Readable while the writer is open: every call is flushed.
    EXPECT_EQ(ReadEvents(path).size(), 4u);
  }
  const std::string name = std::filesystem::path(path).filename().string();
  EXPECT_EQ(std::filesystem::path(path).parent_path(), std::filesystem::path(tbdir));
  ASSERT_TRUE(name.starts_with("events.out.tfevents.")) << name;
  EXPECT_TRUE(name.ends_with("." + HostName())) << name;
  const std::string secs = name.substr(20, name.size() - 20 - HostName().size() - 1);
  EXPECT_NEAR(std::stod(secs), TensorBoardWriter::Now(), 60.0) << name;

  std::vector<RecordProblem> problems;
  const auto events = ReadEvents(path, &problems);
  EXPECT_TRUE(problems.empty());
  ASSERT_EQ(events.size(), 4u);
  EXPECT_EQ(events[0].file_version(), "brain.Event:2");
  EXPECT_NEAR(events[0].wall_time(), TensorBoardWriter::Now(), 60.0);

  EXPECT_EQ(events[1].step(), 1);
  EXPECT_EQ(events[1].wall_time(), 1000.25);
  ASSERT_EQ(events[1].summary().value_size(), 1);
  EXPECT_EQ(events[1].summary().value(0).tag(), "train/loss");
  EXPECT_EQ(events[1].summary().value(0).simple_value(), 0.5f);

  EXPECT_EQ(events[2].step(), 2);
  EXPECT_EQ(events[2].summary().value(0).simple_value(), 0.25f);
  EXPECT_NEAR(events[2].wall_time(), TensorBoardWriter::Now(), 60.0);

  EXPECT_EQ(events[3].step(), 3);
  ASSERT_EQ(events[3].summary().value_size(), 2);
  EXPECT_EQ(events[3].summary().value(0).tag(), "train/kl");
  EXPECT_EQ(events[3].summary().value(0).simple_value(), 0.01f);
  EXPECT_EQ(events[3].summary().value(1).tag(), "episode/return");
  EXPECT_EQ(events[3].summary().value(1).simple_value(), -3.5f);
}

// The bytes TensorFlow's own writer produces for Event{wall_time 2.5, step 7, summary{value{tag
// "a", simple_value 1.0}}}, spelled out from event.proto / summary.proto's field numbers, so a
// change of proto/tensorboard.proto that breaks compatibility fails here.
TEST(TensorBoardTest, WireBytesUseTensorBoardsFieldNumbers) {
  tb::Event e;
  e.set_wall_time(2.5);
  e.set_step(7);
  auto* v = e.mutable_summary()->add_value();
  v->set_tag("a");
  v->set_simple_value(1.0f);
  const std::string expected(
      "\x09\x00\x00\x00\x00\x00\x00\x04\x40"  // field 1, fixed64: 2.5
      "\x10\x07"                              // field 2, varint: 7
      "\x2a\x0a"                              // field 5 (summary), 10 bytes
      "\x0a\x08"                              //   field 1 (value), 8 bytes
      "\x0a\x01\x61"                          //     field 1 (tag): "a"
      "\x15\x00\x00\x80\x3f",                 //     field 2, fixed32: 1.0f
      23);
  EXPECT_EQ(e.SerializeAsString(), expected);
  tb::Event s;
  s.set_step(3);
  s.mutable_session_log()->set_status(tb::SessionLog::START);
  EXPECT_EQ(s.SerializeAsString(), std::string("\x10\x03\x3a\x02\x08\x01", 6));  // field 7 (session_log)
}

TEST(TensorBoardTest, SessionStartIsWritten) {
  TempDir dir;
  TensorBoardWriter w(dir.path());
  w.AddSessionStart(40, 5.0);
  w.Close();
  EXPECT_THROW(w.AddScalar("x", 41, 1.0f), IoError);
  const auto events = ReadEvents(w.path());
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[1].step(), 40);
  EXPECT_EQ(events[1].session_log().status(), tb::SessionLog::START);
}

TEST(TensorBoardTest, TwoWritersInOneSecondGetTwoFiles) {
  TempDir dir;
  TensorBoardWriter a(dir.path());
  TensorBoardWriter b(dir.path());
  EXPECT_NE(a.path(), b.path());
  a.AddScalar("x", 1, 1.0f);
  b.AddScalar("x", 1, 2.0f);
  EXPECT_EQ(ReadEvents(a.path()).back().summary().value(0).simple_value(), 1.0f);
  EXPECT_EQ(ReadEvents(b.path()).back().summary().value(0).simple_value(), 2.0f);
}

TEST(TensorBoardTest, TornLastRecordLosesOnlyThatRecord) {
  TempDir dir;
  std::string path;
  {
    TensorBoardWriter w(dir.path());
    path = w.path();
    for (int i = 0; i < 5; ++i) w.AddScalar("x", i, static_cast<float>(i));
  }
  // A crash in the middle of the last write.
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 3);
  std::vector<RecordProblem> problems;
  const auto events = ReadEvents(path, &problems);
  ASSERT_EQ(events.size(), 5u);  // file_version + 4 scalars
  EXPECT_EQ(events.back().step(), 3);
  ASSERT_EQ(problems.size(), 1u);
}

TEST(TensorBoardTest, UncreatableFolderIsAnIoError) {
  TempDir dir;
  std::ofstream(dir / "file") << "x";
  EXPECT_THROW(TensorBoardWriter(dir / "file/tb"), IoError);
}

}  // namespace
}  // namespace qs::io
