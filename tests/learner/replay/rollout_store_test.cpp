// RolloutStore: rotation, finish by rename, what a crash leaves, disk full, unwritable folders.
#include "learner/replay/rollout_store.h"

#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "common/config/storage_config.h"
#include "common/error.h"
#include "learner/replay/replay_stats.h"
#include "learner/replay/rollout_files.h"
#include "tests/learner/replay/fake_rollouts.h"
#include "common/io/temp_dir.h"

namespace qs {
namespace {

namespace fs = std::filesystem;
using testing::FakeChunk;
using testing::FakeEpisode;
using testing::FilesEndingWith;
using io::TempDir;

RunConfig TestRun() {
  RunConfig run;
  run.set_run_id("store-test");
  run.mutable_ppo()->set_seq_len(4);
  return run;
}

// Every record of the files, in order.
std::vector<RolloutRecord> ReadAll(const std::vector<std::string>& files, std::vector<io::RecordProblem>* problems = nullptr) {
  std::vector<RolloutRecord> out;
  for (const auto& f : files) {
    RolloutFileReader r(f);
    RolloutRecord rec;
    while (r.Next(&rec)) out.push_back(rec);
    if (problems) problems->insert(problems->end(), r.problems().begin(), r.problems().end());
  }
  return out;
}

TEST(RolloutStoreTest, RotatesBySizeAndFinishesEachFileByRename) {
  const TempDir tmp_dir;
  const std::filesystem::path tmp(tmp_dir.path());
  const std::string dir = (tmp / "rollouts").string();
  RolloutStore store({dir, 250 * 1024, "learner", TestRun()});
  std::vector<RolloutChunk> written;
  for (uint64_t i = 0; i < 10; ++i) {
    written.push_back(FakeChunk(1, 0, i, 3, 100 * 1024));
    store.AddChunk(written.back());
    if (i % 3 == 2) store.AddEpisode(FakeEpisode(1, 0, i / 3, 1.5f, i % 2 == 0));
  }
  // 10 chunks of ~100 KiB with a 250 KiB limit: a file is finished after every third chunk, so
  // three are finished and the tenth chunk is in an unfinished one.
  EXPECT_EQ(FilesEndingWith(dir, ".qsr").size(), 3u);
  ASSERT_EQ(FilesEndingWith(dir, ".qsr.tmp").size(), 1u);
  EXPECT_EQ(store.status().files_finished(), 3u);
  EXPECT_TRUE(store.status().active());
  store.Finish();
  EXPECT_TRUE(FilesEndingWith(dir, ".qsr.tmp").empty());
  const auto files = FilesEndingWith(dir, ".qsr");
  ASSERT_EQ(files.size(), 4u);
  EXPECT_EQ(ListRolloutFiles({dir}), files);  // name order is write order
  for (const auto& f : files) EXPECT_NE(fs::path(f).filename().string().rfind("learner-", 0), std::string::npos) << f;

  // Each file starts with the RunConfig; chunks come back in order, byte for byte.
  std::vector<io::RecordProblem> problems;
  std::vector<RolloutChunk> read;
  int episodes = 0;
  for (const auto& f : files) {
    const auto recs = ReadAll({f}, &problems);
    ASSERT_FALSE(recs.empty());
    EXPECT_TRUE(recs.front().has_run()) << f;
    EXPECT_EQ(recs.front().run().run_id(), "store-test");
    for (size_t i = 1; i < recs.size(); ++i) {
      EXPECT_FALSE(recs[i].has_run());
      if (recs[i].has_chunk()) read.push_back(recs[i].chunk());
      episodes += recs[i].has_episode();
    }
  }
  EXPECT_TRUE(problems.empty());
  ASSERT_EQ(read.size(), written.size());
  for (size_t i = 0; i < read.size(); ++i) EXPECT_EQ(read[i].SerializeAsString(), written[i].SerializeAsString()) << i;
  EXPECT_EQ(episodes, 3);
  const RecordingStatus& s = store.status();
  EXPECT_EQ(s.chunks(), 10u);
  EXPECT_EQ(s.episodes(), 3u);
  EXPECT_EQ(s.files_finished(), 4u);
  uint64_t on_disk = 0;
  for (const auto& f : files) on_disk += fs::file_size(f);
  EXPECT_EQ(s.bytes(), on_disk);
  EXPECT_EQ(s.error(), "");
  // Finish with nothing open is a no-op; the next record begins a fifth file.
  store.Finish();
  store.AddChunk(FakeChunk(1, 0, 10, 3, 10));
  store.Finish();
  EXPECT_EQ(FilesEndingWith(dir, ".qsr").size(), 5u);
}

// storage.max_gb: at every rotation the oldest finished files go, so the folder never holds more
// than the limit; what is left is the newest chunks, and the removals are counted.
TEST(RolloutStoreTest, AByteLimitRemovesTheOldestFinishedFiles) {
  const TempDir tmp_dir;
  const std::string dir = (std::filesystem::path(tmp_dir.path()) / "rollouts").string();
  RolloutStoreOptions o{dir, 100 * 1024, "learner", TestRun()};
  o.max_bytes = 350 * 1024;
  RolloutStore store(o);
  auto folder_bytes = [&] {
    uint64_t n = 0;
    for (const auto& e : fs::directory_iterator(dir)) n += e.file_size();
    return n;
  };
  uint64_t most = 0;
  for (uint64_t i = 0; i < 30; ++i) {
    store.AddChunk(FakeChunk(1, 0, i, 3, 40 * 1024));
    most = std::max(most, folder_bytes());
  }
  store.Finish();
  EXPECT_LE(most, o.max_bytes) << "the folder went over the limit";
  EXPECT_LE(folder_bytes(), o.max_bytes);
  const RecordingStatus& s = store.status();
  EXPECT_GT(s.files_removed(), 0u);
  EXPECT_EQ(s.bytes_removed() + folder_bytes(), s.bytes());  // removed + kept = written
  // The chunks left are the newest ones, contiguous up to the last.
  std::vector<uint64_t> left;
  for (const RolloutRecord& r : ReadAll(ListRolloutFiles({dir})))
    if (r.has_chunk()) left.push_back(r.chunk().chunk_index());
  ASSERT_FALSE(left.empty());
  EXPECT_EQ(left.back(), 29u);
  for (size_t i = 1; i < left.size(); ++i) EXPECT_EQ(left[i], left[i - 1] + 1);
  EXPECT_GT(left.front(), 0u);
}

TEST(RolloutStoreTest, ARecordHoldsTheChunkAsItsOwnSerialisation) {
  const TempDir tmp_dir;
  const std::filesystem::path tmp(tmp_dir.path());
  const std::string dir = (tmp / "r").string();
  const RolloutChunk chunk = FakeChunk(2, 1, 7, 9, 1000);
  {
    RolloutStore store({dir, 1 << 20, "learner", TestRun()});
    store.AddChunk(chunk);
    store.Finish();
  }
  io::RecordReader reader(FilesEndingWith(dir, ".qsr").at(0));
  std::string data;
  ASSERT_TRUE(reader.Next(&data));  // the RunConfig
  ASSERT_TRUE(reader.Next(&data));
  // RolloutRecord field 2 (chunk), length-delimited: tag 0x12, varint length, then the bytes the
  // actor's Writer put in the DDS envelope.
  const std::string wire = chunk.SerializeAsString();
  ASSERT_GT(data.size(), wire.size());
  EXPECT_EQ(static_cast<uint8_t>(data[0]), 0x12);
  EXPECT_EQ(data.substr(data.size() - wire.size()), wire);
  RolloutRecord rec;
  ASSERT_TRUE(rec.ParseFromString(data));
  EXPECT_EQ(rec.chunk().SerializeAsString(), wire);
}

// A child process records, then dies by SIGKILL: what it leaves is an unfinished file with every
// chunk it had added, and nothing under a final name.
TEST(RolloutStoreTest, ASigkilledWriterLeavesAnUnfinishedFileWithEveryChunkItAdded) {
  const TempDir tmp_dir;
  const std::filesystem::path tmp(tmp_dir.path());
  const std::string dir = (tmp / "rollouts").string();
  const pid_t child = fork();  // no exec (so not common/process.h): the child runs this code
  ASSERT_GE(child, 0);
  if (child == 0) {
    RolloutStore store({dir, 64 << 20, "learner", TestRun()});
    for (uint64_t i = 0; i < 5; ++i) store.AddChunk(FakeChunk(0, 0, i, 1, 50 * 1024));
    store.AddEpisode(FakeEpisode(0, 0, 0, 2.0f, true));
    raise(SIGKILL);
    _exit(3);  // not reached
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  EXPECT_TRUE(FilesEndingWith(dir, ".qsr").empty());
  const auto tmpfiles = FilesEndingWith(dir, ".qsr.tmp");
  ASSERT_EQ(tmpfiles.size(), 1u);
  std::vector<io::RecordProblem> problems;
  const auto recs = ReadAll(tmpfiles, &problems);
  EXPECT_TRUE(problems.empty());
  ASSERT_EQ(recs.size(), 7u);  // config, 5 chunks, 1 episode
  for (uint64_t i = 0; i < 5; ++i) EXPECT_EQ(recs[1 + i].chunk().chunk_index(), i);
  EXPECT_TRUE(recs[6].has_episode());
  const RolloutStats st = ComputeRolloutStats(ListRolloutFiles({dir}));
  ASSERT_EQ(st.files.size(), 1u);
  EXPECT_TRUE(st.files[0].unfinished);
  EXPECT_EQ(st.chunks, 5u);
}

// Killed at a random moment while writing: the file reads back up to the last whole record,
// which includes every chunk whose AddChunk had returned; any damage is a torn tail.
TEST(RolloutStoreTest, KilledMidRecordTheFileReadsBackUpToTheLastWholeRecord) {
  const TempDir tmp_dir;
  const std::filesystem::path tmp(tmp_dir.path());
  const std::string dir = (tmp / "rollouts").string();
  int acks[2];
  ASSERT_EQ(pipe(acks), 0);
  const pid_t child = fork();  // no exec (so not common/process.h): the child runs this code
  ASSERT_GE(child, 0);
  if (child == 0) {
    close(acks[0]);
    RolloutStore store({dir, 1ull << 40, "learner", TestRun()});
    for (uint32_t i = 0;; ++i) {
      store.AddChunk(FakeChunk(0, 0, i, 1, 300 * 1024 + (i % 7) * 4096));
      if (write(acks[1], &i, sizeof i) != sizeof i) _exit(4);
    }
  }
  close(acks[1]);
  // Let it write some chunks, then kill it while it writes more.
  uint32_t last = 0;
  for (int n = 0; n < 20; ++n) ASSERT_EQ(read(acks[0], &last, sizeof last), static_cast<ssize_t>(sizeof last));
  kill(child, SIGKILL);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  for (uint32_t v; read(acks[0], &v, sizeof v) == sizeof v;) last = v;  // acks already in the pipe
  close(acks[0]);

  const auto files = FilesEndingWith(dir, ".qsr.tmp");
  ASSERT_EQ(files.size(), 1u);
  RolloutFileReader reader(files[0]);
  RolloutRecord rec;
  ASSERT_TRUE(reader.Next(&rec));
  ASSERT_TRUE(rec.has_run());
  uint64_t expect = 0;
  while (reader.Next(&rec)) {
    ASSERT_TRUE(rec.has_chunk());
    EXPECT_EQ(rec.chunk().chunk_index(), expect) << "chunks come back in order, none missing";
    EXPECT_EQ(rec.chunk().SerializeAsString(), FakeChunk(0, 0, expect, 1, 300 * 1024 + (expect % 7) * 4096).SerializeAsString());
    ++expect;
  }
  EXPECT_GE(expect, static_cast<uint64_t>(last) + 1) << "a chunk whose AddChunk returned is in the file";
  EXPECT_LE(expect, static_cast<uint64_t>(last) + 2) << "at most the one being added after the last ack";
  ASSERT_LE(reader.problems().size(), 1u);
  if (!reader.problems().empty()) {  // the kill tore the last record
    const auto& p = reader.problems().front();
    EXPECT_EQ(p.offset + p.skipped_bytes, reader.file_size()) << p.reason;
  }
}

// Captures what the store logs, to check "logged once".
struct LogCapture {
  std::shared_ptr<spdlog::sinks::ringbuffer_sink_mt> sink = std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(64);
  std::shared_ptr<spdlog::logger> previous = spdlog::default_logger();
  LogCapture() { spdlog::set_default_logger(std::make_shared<spdlog::logger>("test", sink)); }
  ~LogCapture() { spdlog::set_default_logger(previous); }
  int Count(const std::string& needle) const {
    int n = 0;
    for (const auto& line : sink->last_formatted()) n += line.find(needle) != std::string::npos;
    return n;
  }
};

TEST(RolloutStoreTest, AnUnwritableFolderStopsRecordingOnceWithTheErrorAndNeverThrows) {
  const TempDir tmp_dir;
  const std::filesystem::path tmp(tmp_dir.path());
  // A regular file where the folder should be: fails for root too (permissions would not).
  { std::ofstream(tmp / "rollouts") << "not a folder"; }
  const std::string dir = (tmp / "rollouts" / "inner").string();
  LogCapture log;
  RolloutStore store({dir, 1 << 20, "learner", TestRun()});
  EXPECT_TRUE(store.active());
  for (uint64_t i = 0; i < 5; ++i) EXPECT_NO_THROW(store.AddChunk(FakeChunk(0, 0, i, 1, 100)));
  EXPECT_NO_THROW(store.AddEpisode(FakeEpisode(0, 0, 0, 1, false)));
  EXPECT_NO_THROW(store.Finish());
  const RecordingStatus& s = store.status();
  EXPECT_TRUE(s.enabled());
  EXPECT_FALSE(s.active());
  EXPECT_EQ(s.chunks(), 0u);
  EXPECT_EQ(s.episodes(), 0u);
  EXPECT_NE(s.error().find(dir), std::string::npos) << s.error();
  EXPECT_NE(s.error().find("Not a directory"), std::string::npos) << s.error();
  EXPECT_EQ(s.error().find('\n'), std::string::npos) << "one line";
  EXPECT_EQ(log.Count("rollout recording stopped"), 1);
}

TEST(RolloutStoreTest, RotateMbIsCheckedWithTheFieldName) {
  StorageConfig s;
  EXPECT_NO_THROW(ValidateStorage(s));
  s.set_rotate_mb(0);
  try {
    ValidateStorage(s);
    FAIL() << "rotate_mb 0 accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("storage.rotate_mb = 0 is out of range"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(s.record_rollouts());  // on by default
}

// Disk full for real: a 512 KiB tmpfs, mounted in a private mount namespace of a child process
// (root, or a kernel that lets the user create one). The child reports what it saw on a pipe:
// it has to check the files itself, since the tmpfs goes away with its namespace.
TEST(RolloutStoreTest, DiskFullStopsRecordingAndKeepsTheFinishedFiles) {
  const TempDir tmp_dir;
  const std::filesystem::path tmp(tmp_dir.path());
  const std::string mnt = (tmp / "small").string();
  fs::create_directories(mnt);
  int out[2];
  ASSERT_EQ(pipe(out), 0);
  const pid_t child = fork();  // no exec (so not common/process.h): the child runs this code
  ASSERT_GE(child, 0);
  if (child == 0) {
    close(out[0]);
    auto report = [&](const std::string& s) {
      (void)!write(out[1], s.data(), s.size());
      _exit(0);
    };
    if (unshare(CLONE_NEWNS) != 0 && unshare(CLONE_NEWUSER | CLONE_NEWNS) != 0)
      report(std::string("SKIP cannot create a mount namespace: ") + std::strerror(errno));
    if (mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0)
      report(std::string("SKIP cannot make mounts private: ") + std::strerror(errno));
    if (mount("qs-test", mnt.c_str(), "tmpfs", 0, "size=512k") != 0)
      report(std::string("SKIP cannot mount a tmpfs: ") + std::strerror(errno));
    std::ostringstream os;
    {
      LogCapture log;
      RolloutStore store({mnt + "/rollouts", 150 * 1024, "learner", TestRun()});
      uint64_t i = 0;
      for (; i < 100 && store.active(); ++i) store.AddChunk(FakeChunk(0, 0, i, 1, 60 * 1024));
      for (int k = 0; k < 3; ++k) store.AddChunk(FakeChunk(0, 0, i++, 1, 60 * 1024));  // after the failure: no-ops
      store.Finish();
      const RecordingStatus& s = store.status();
      os << "active=" << s.active() << "\nchunks=" << s.chunks() << "\nfinished=" << s.files_finished()
         << "\nlogged=" << log.Count("rollout recording stopped") << "\nerror=" << s.error() << "\n";
      // What is on the small disk: finished files complete, the one it was writing unfinished.
      const auto files = ListRolloutFiles({mnt + "/rollouts"});
      const RolloutStats st = ComputeRolloutStats(files);
      uint64_t finished_chunks = 0, finished_problems = 0, unfinished = 0;
      for (const auto& f : st.files) {
        if (f.unfinished) {
          ++unfinished;
        } else {
          finished_chunks += f.chunks;
          finished_problems += f.problems.size();
        }
      }
      os << "files_finished_on_disk=" << st.files.size() - unfinished << "\nunfinished=" << unfinished
         << "\nfinished_chunks=" << finished_chunks << "\nfinished_problems=" << finished_problems
         << "\nduplicates=" << st.duplicate_chunks << "\nall_chunks=" << st.chunks << "\n";
    }
    report(os.str());
  }
  close(out[1]);
  std::string got;
  char buf[4096];
  for (ssize_t n; (n = read(out[0], buf, sizeof buf)) > 0;) got.append(buf, static_cast<size_t>(n));
  close(out[0]);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << got;
  if (got.rfind("SKIP", 0) == 0) GTEST_SKIP() << "disk-full test needs a private tmpfs: " << got;
  std::map<std::string, std::string> kv;
  std::istringstream in(got);
  for (std::string line; std::getline(in, line);) {
    const auto eq = line.find('=');
    if (eq != std::string::npos) kv[line.substr(0, eq)] = line.substr(eq + 1);
  }
  EXPECT_EQ(kv["active"], "0") << got;
  EXPECT_NE(kv["error"].find("No space left on device"), std::string::npos) << got;
  EXPECT_NE(kv["error"].find(mnt), std::string::npos) << "names the file: " << got;
  EXPECT_EQ(kv["logged"], "1") << got;
  // 512 KiB hold a few ~60 KiB chunks per 150 KiB file: some files were finished before it filled.
  EXPECT_GE(std::stoi(kv["finished"]), 1) << got;
  EXPECT_EQ(kv["files_finished_on_disk"], kv["finished"]) << got;
  EXPECT_EQ(kv["unfinished"], "1") << got;
  EXPECT_EQ(kv["finished_problems"], "0") << "a finished file is complete: " << got;
  EXPECT_EQ(kv["duplicates"], "0") << got;
  // Every chunk counted as recorded reads back (the unfinished file holds those after the last
  // finished file, up to the failed write).
  EXPECT_EQ(kv["all_chunks"], kv["chunks"]) << got;
  EXPECT_GE(std::stoi(kv["finished_chunks"]), 2) << got;
}

}  // namespace
}  // namespace qs
