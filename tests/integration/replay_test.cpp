// The rollout store with real processes: a learner and an actor record a run (and qs-replay
// record records it beside them); qs-replay stats counts exactly the chunks the learner trained
// on; a second learner with --from-replay trains from `qs-replay publish`; qs-replay render
// writes a playable video; a learner whose rollout disk fills keeps training.
#include <gtest/gtest.h>
#include <sched.h>
#include <sys/mount.h>
#include <unistd.h>

#include <opencv2/videoio.hpp>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

#include "common/error.h"
#include "learner/replay/replay_stats.h"
#include "learner/replay/rollout_files.h"
#include "learner/service/metrics_log.h"
#include "tests/integration/process.h"
#include "common/io/temp_dir.h"

namespace qs {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// Per-process DDS domains, offsets 10.. from train_over_dds_test's base, kept within 0 .. 230.
uint32_t ReplayDomain(uint32_t offset) { return 20 + static_cast<uint32_t>((getpid() % 200 + offset) % 211); }

// Raw chunks by default (transport.obs_codec none): the file rotation and disk-full tests count on
// their size, and they stand for the files written before compression.
std::string TinyConfig(const std::string& run, uint32_t domain, int total_steps, const std::string& extra = "",
                       const std::string& codec = "none") {
  return "run_id: \"" + run + "\"\n"
         "scenario { preset: \"multi-room\" }\n"
         "env { max_steps: 20 }\n"
         "network { conv1_channels: 4 conv2_channels: 4 conv3_channels: 4 encoder_features: 16 "
         "action_features: 8 lstm_hidden: 16 head_hidden: 8 }\n"
         "ppo { n_envs: 2 n_steps: 32 seq_len: 16 minibatch_size: 32 total_steps: " + std::to_string(total_steps) + " }\n"
         "transport { domain_id: " + std::to_string(domain) + " heartbeat_period_s: 0.2 obs_codec: \"" + codec + "\" }\n"
         "storage { rotate_mb: 1 }\n" + extra;
}

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::vector<std::string> Lines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

using testing::Shell;

bool ExitedOk(int status) { return status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0; }

bool WaitForText(const fs::path& log, const std::string& text, std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (ReadText(log).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

TEST(ReplayTest, ARecordedRunCountsExactlyAndReplaysIntoANewLearnerAndRenders) {
  const io::TempDir tmp;
  const fs::path dir(tmp.path());
  const uint32_t domain = ReplayDomain(10);
  const std::string run = "it-replay", run2 = "it-replay-2", D = std::to_string(domain);
  testing::KillChildrenOnExit children;
  { std::ofstream(dir / "tiny.pbtxt") << TinyConfig(run, domain, 128); }  // 2 updates of 64 steps
  const fs::path runs = dir / "runs";

  // 1. Record: the learner's own store, and a standalone recorder beside it.
  const pid_t learner = children.Add(testing::Spawn({QS_LEARNER_BIN, "--config", (dir / "tiny.pbtxt").string(), "--runs-dir",
                                        runs.string(), "--checkpoint-every", "1"},
                                       (dir / "learner.log").string()));
  const pid_t recorder = children.Add(testing::Spawn({QS_REPLAY_BIN, "record", "--run", run, "--runs-dir", runs.string(), "--domain=" + D},
                                        (dir / "recorder.log").string()));
  ASSERT_TRUE(WaitForText(dir / "recorder.log", "recording run", 30s)) << ReadText(dir / "recorder.log");
  const pid_t actor = children.Add(testing::Spawn({QS_ACTOR_BIN, "--run", run, "--envs", "2", "--domain=" + D}, (dir / "actor.log").string()));
  const int learner_status = testing::WaitExit(learner, 120s);
  ASSERT_TRUE(ExitedOk(learner_status)) << ReadText(dir / "learner.log");
  // The recorder records what it hears: until it holds the 8 chunks the learner trained on (its
  // open file is read as it grows), for at most 10 s; the assertions below need at least one.
  auto recorded_chunks = [&]() -> uint64_t {
    try {
      return ComputeRolloutStats(ListRolloutFiles({(runs / run / "recorded").string()})).chunks;
    } catch (const IoError&) {  // no folder or no file yet
      return 0;
    }
  };
  for (const auto deadline = std::chrono::steady_clock::now() + 10s;
       recorded_chunks() < 8 && std::chrono::steady_clock::now() < deadline;) {
    std::this_thread::sleep_for(50ms);
  }
  kill(recorder, SIGTERM);
  const int recorder_status = testing::WaitExit(recorder, 20s);
  testing::Stop(actor);
  ASSERT_TRUE(ExitedOk(recorder_status)) << ReadText(dir / "recorder.log");

  // 2. The learner's store holds exactly the chunks it trained on: env_steps / seq_len of them,
  // each key once, in finished files.
  const auto metrics = Lines(runs / run / "metrics.jsonl");
  ASSERT_EQ(metrics.size(), 2u);
  const std::string& last = metrics.back();
  const TrainingMetrics last_m = ParseMetricsLine(last, "metrics.jsonl's last line");
  const uint64_t env_steps = static_cast<uint64_t>(last_m.env_steps());
  EXPECT_EQ(env_steps, 128u);
  EXPECT_TRUE(last_m.recording().active()) << last;
  const RolloutStats st = ComputeRolloutStats(ListRolloutFiles({(runs / run / "rollouts").string()}));
  EXPECT_EQ(st.steps, env_steps);
  EXPECT_EQ(st.chunks, env_steps / 16);
  EXPECT_EQ(st.duplicate_chunks, 0u);
  EXPECT_EQ(st.actors, (std::set<uint32_t>{0}));
  // max_policy_lag 1: the first batch is v0, the second v0 or v1 (whatever the actor had queued).
  ASSERT_FALSE(st.policy_versions.empty());
  EXPECT_EQ(*st.policy_versions.begin(), 0u);
  EXPECT_LE(*st.policy_versions.rbegin(), 1u);
  // A 16-step chunk is about 340 kB: the 4th chunk of a file takes it past 1 MiB and finishes
  // it, so 8 chunks fill 2 files (and episodes arriving after the last chunk begin a third).
  EXPECT_GE(st.files.size(), 2u);
  EXPECT_EQ(st.files[0].chunks, 4u);
  uint64_t problems = 0;
  for (const auto& f : st.files) {
    EXPECT_FALSE(f.unfinished) << f.path;
    problems += f.problems.size();
  }
  EXPECT_EQ(problems, 0u);
  // Each summary names its episode as the chunks do: complete 20-step episodes have all their
  // steps stored under the summary's (actor, env, episode id).
  EXPECT_GE(st.episodes, 2u) << "20-step episodes ended";
  int complete = 0;
  for (const auto& e : st.episode_list) {
    if (!e.has_summary) continue;
    EXPECT_LE(e.stored_steps, static_cast<uint64_t>(e.steps)) << e.actor << "/" << e.env << "/" << e.episode;
    complete += e.stored_steps == static_cast<uint64_t>(e.steps);
  }
  EXPECT_GE(complete, 2);
  std::string out;
  ASSERT_EQ(Shell(std::string(QS_REPLAY_BIN) + " stats --json " + (runs / run / "rollouts").string(), &out), 0) << out;
  EXPECT_NE(out.find("\"chunks\": 8, \"steps\": 128, \"duplicate_chunks\": 0"), std::string::npos) << out;
  EXPECT_NE(out.find("\"unfinished_files\": []"), std::string::npos) << out;

  // The recorder finished its file on SIGTERM and recorded the run's chunks too.
  EXPECT_NE(ReadText(dir / "recorder.log").find("recorded "), std::string::npos) << ReadText(dir / "recorder.log");
  const RolloutStats rec = ComputeRolloutStats(ListRolloutFiles({(runs / run / "recorded").string()}));
  EXPECT_GE(rec.chunks, 1u);
  EXPECT_EQ(rec.duplicate_chunks, 0u);
  for (const auto& f : rec.files) {
    EXPECT_FALSE(f.unfinished) << f.path;
    EXPECT_TRUE(f.problems.empty()) << f.path;
  }

  // 3. A new learner, new run id, trains one update from the stored chunks.
  const pid_t learner2 = children.Add(testing::Spawn({QS_LEARNER_BIN, "--config", (dir / "tiny.pbtxt").string(), "--runs-dir",
                                         runs.string(), "--run", run2, "--from-replay", "--env-steps", "64"},
                                        (dir / "learner2.log").string()));
  const pid_t publish = children.Add(testing::Spawn({QS_REPLAY_BIN, "publish", (runs / run / "rollouts").string(), "--run", run2,
                                        "--domain=" + D, "--wait", "60"},
                                       (dir / "publish.log").string()));
  const int learner2_status = testing::WaitExit(learner2, 90s);
  const int publish_status = testing::WaitExit(publish, 30s);
  ASSERT_TRUE(ExitedOk(learner2_status)) << ReadText(dir / "learner2.log");
  ASSERT_TRUE(ExitedOk(publish_status)) << ReadText(dir / "publish.log");
  EXPECT_NE(ReadText(dir / "publish.log").find("published "), std::string::npos) << ReadText(dir / "publish.log");
  const auto metrics2 = Lines(runs / run2 / "metrics.jsonl");
  ASSERT_EQ(metrics2.size(), 1u);
  const TrainingMetrics first2 = ParseMetricsLine(metrics2[0], "the replayed run's first line");
  EXPECT_EQ(first2.update(), 1u) << metrics2[0];
  EXPECT_EQ(first2.env_steps(), 64) << metrics2[0];
  EXPECT_EQ(first2.dropped().wrong_run(), 0u) << metrics2[0];
  EXPECT_EQ(first2.dropped().stale(), 0u) << metrics2[0];
  EXPECT_FALSE(first2.recording().enabled()) << metrics2[0];
  EXPECT_FALSE(fs::exists(runs / run2 / "rollouts")) << "replayed chunks are not recorded again";

  // 4. An episode as a video: one frame per stored step, readable by OpenCV.
  const StoredEpisode* ep = nullptr;
  for (const auto& e : st.episode_list)
    if (e.has_summary && e.stored_steps > 0 && (!ep || e.stored_steps > ep->stored_steps)) ep = &e;
  ASSERT_NE(ep, nullptr);
  const std::string id = std::to_string(ep->actor) + "/" + std::to_string(ep->env) + "/" + std::to_string(ep->episode);
  const fs::path mp4 = dir / "video" / "episode.mp4";
  ASSERT_EQ(Shell(std::string(QS_REPLAY_BIN) + " render " + (runs / run / "rollouts").string() + " --episode " + id +
                      " --out " + mp4.string(),
                  &out),
            0)
      << out;
  cv::VideoCapture video(mp4.string());
  ASSERT_TRUE(video.isOpened()) << mp4;
  int frames = 0;
  cv::Mat frame;
  while (video.read(frame)) {
    EXPECT_EQ(frame.cols, 4 * 336);
    EXPECT_EQ(frame.rows, 336 + 32);
    ++frames;
  }
  EXPECT_EQ(frames, static_cast<int>(ep->stored_steps)) << out;
  // An episode that is not there is a one-line error.
  ASSERT_EQ(Shell(std::string(QS_REPLAY_BIN) + " render " + (runs / run / "rollouts").string() +
                      " --episode 7/7/7 --out " + (dir / "none.mp4").string(),
                  &out),
            1);
  EXPECT_NE(out.find("qs-replay: episode 7/7/7: no stored step"), std::string::npos) << out;
}

// Starts argv with its rollouts folder on a tmpfs of tmpfs_size, in a private mount namespace
// (so the mount is the child's alone). Returns the pid, or -1 if the namespace cannot be made.
// fork and exec, not common/process.h: the child must unshare and mount before it execs.
pid_t SpawnWithSmallDisk(const std::vector<std::string>& argv, const std::string& log, const std::string& mount_at,
                         const std::string& tmpfs_size, std::string* why) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const std::string opts = "size=" + tmpfs_size;
  int report[2];
  if (pipe2(report, O_CLOEXEC) != 0) return -1;
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {  // only system calls from here to exec
    close(report[0]);
    auto fail = [&](const char* what) {
      const int e = errno;
      (void)!write(report[1], what, std::strlen(what));
      (void)!write(report[1], ": ", 2);
      (void)!write(report[1], std::strerror(e), std::strlen(std::strerror(e)));
      _exit(77);
    };
    if (unshare(CLONE_NEWNS) != 0) fail("unshare(CLONE_NEWNS)");
    if (mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0) fail("mount --make-rprivate /");
    if (mount("qs-test", mount_at.c_str(), "tmpfs", 0, opts.c_str()) != 0) fail("mount tmpfs");
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd < 0) fail("open log");
    dup2(fd, 1);
    dup2(fd, 2);
    execv(args[0], args.data());
    fail("execv");
  }
  close(report[1]);
  char buf[256];
  const ssize_t n = read(report[0], buf, sizeof buf);  // EOF at exec (close-on-exec): it started
  close(report[0]);
  if (n > 0) {
    *why = std::string(buf, static_cast<size_t>(n));
    testing::WaitExit(pid, 5s);
    return -1;
  }
  return pid;
}

TEST(ReplayTest, ALearnerWhoseRolloutDiskFillsReportsItOnceAndKeepsTraining) {
  const io::TempDir tmp;
  const fs::path dir(tmp.path());
  const uint32_t domain = ReplayDomain(11);
  const std::string run = "it-disk-full", D = std::to_string(domain);
  testing::KillChildrenOnExit children;
  const fs::path rollouts = dir / "runs" / run / "rollouts";
  fs::create_directories(rollouts);
  { std::ofstream(dir / "tiny.pbtxt") << TinyConfig(run, domain, 128); }
  std::string why;
  // 600 kB: the first chunk fits, the second does not.
  const pid_t learner = SpawnWithSmallDisk({QS_LEARNER_BIN, "--config", (dir / "tiny.pbtxt").string(), "--runs-dir",
                                            (dir / "runs").string()},
                                           (dir / "learner.log").string(), rollouts.string(), "600k", &why);
  if (learner < 0) GTEST_SKIP() << "needs a private tmpfs (root or user namespaces): " << why;
  children.Add(learner);
  const pid_t actor = children.Add(testing::Spawn({QS_ACTOR_BIN, "--run", run, "--envs", "2", "--domain=" + D}, (dir / "actor.log").string()));
  const int status = testing::WaitExit(learner, 120s);
  testing::Stop(actor);
  const std::string log = ReadText(dir / "learner.log");
  ASSERT_TRUE(ExitedOk(status)) << log;
  // Both updates happened; the metrics say recording stopped, and why.
  const auto metrics = Lines(dir / "runs" / run / "metrics.jsonl");
  ASSERT_EQ(metrics.size(), 2u) << log;
  for (const auto& m : metrics) {
    const RecordingStatus rec = ParseMetricsLine(m, "metrics.jsonl").recording();
    EXPECT_TRUE(rec.enabled()) << m;
    EXPECT_FALSE(rec.active()) << m;
    EXPECT_NE(rec.error().find("No space left on device"), std::string::npos) << m;
    EXPECT_EQ(rec.chunks(), 1u) << m;  // the first fits, the second does not
  }
  EXPECT_EQ(ParseMetricsLine(metrics.back(), "metrics.jsonl").env_steps(), 128);
  size_t logged = 0;
  for (size_t at = 0; (at = log.find("rollout recording stopped", at)) != std::string::npos; ++at) ++logged;
  EXPECT_EQ(logged, 1u) << log;
}

// With zstd chunks (the default codec) the store keeps them compressed, as received, and render
// decodes them: one frame per stored step.
TEST(ReplayTest, ZstdChunksAreStoredAsReceivedAndRender) {
  const io::TempDir tmp;
  const fs::path dir(tmp.path());
  const uint32_t domain = ReplayDomain(14);
  const std::string run = "it-zstd", D = std::to_string(domain);
  testing::KillChildrenOnExit children;
  { std::ofstream(dir / "tiny.pbtxt") << TinyConfig(run, domain, 64, "", "zstd"); }
  const fs::path runs = dir / "runs";
  const pid_t learner = children.Add(testing::Spawn(
      {QS_LEARNER_BIN, "--config", (dir / "tiny.pbtxt").string(), "--runs-dir", runs.string()}, (dir / "learner.log").string()));
  const pid_t actor =
      children.Add(testing::Spawn({QS_ACTOR_BIN, "--run", run, "--envs", "2", "--domain=" + D}, (dir / "actor.log").string()));
  const int status = testing::WaitExit(learner, 120s);
  testing::Stop(actor);
  ASSERT_TRUE(ExitedOk(status)) << ReadText(dir / "learner.log");
  const auto files = ListRolloutFiles({(runs / run / "rollouts").string()});
  const RolloutStats st = ComputeRolloutStats(files);
  EXPECT_EQ(st.chunks, 4u);
  EXPECT_EQ(st.steps, 64u);
  // The stored chunks are the actor's zstd chunks, far smaller than their 16 x 3 x 84 x 84 planes.
  RolloutFileReader reader(files.at(0));
  RolloutRecord record;
  int chunks = 0;
  while (reader.Next(&record)) {
    if (!record.has_chunk()) continue;
    ++chunks;
    EXPECT_EQ(record.chunk().obs_codec(), OBS_ZSTD);
    EXPECT_LT(record.chunk().observations().size(), 16u * 3 * 84 * 84 / 5);
  }
  EXPECT_GT(chunks, 0);
  const StoredEpisode* ep = nullptr;
  for (const auto& e : st.episode_list)
    if (e.has_summary && e.stored_steps > 0 && (!ep || e.stored_steps > ep->stored_steps)) ep = &e;
  ASSERT_NE(ep, nullptr);
  const std::string id = std::to_string(ep->actor) + "/" + std::to_string(ep->env) + "/" + std::to_string(ep->episode);
  std::string out;
  const fs::path mp4 = dir / "episode.mp4";
  ASSERT_EQ(Shell(std::string(QS_REPLAY_BIN) + " render " + (runs / run / "rollouts").string() + " --episode " + id +
                      " --out " + mp4.string(),
                  &out),
            0)
      << out;
  cv::VideoCapture video(mp4.string());
  int frames = 0;
  for (cv::Mat frame; video.read(frame);) ++frames;
  EXPECT_EQ(frames, static_cast<int>(ep->stored_steps)) << out;
}

TEST(ReplayTest, RecordRolloutsFalseRecordsNothing) {
  const io::TempDir tmp;
  const fs::path dir(tmp.path());
  const uint32_t domain = ReplayDomain(13);
  const std::string run = "it-no-recording", D = std::to_string(domain);
  testing::KillChildrenOnExit children;
  { std::ofstream(dir / "tiny.pbtxt") << TinyConfig(run, domain, 64); }
  const pid_t learner = children.Add(testing::Spawn({QS_LEARNER_BIN, "--config", (dir / "tiny.pbtxt").string(), "--runs-dir",
                                                     (dir / "runs").string(), "--set", "storage.record_rollouts=false"},
                                                    (dir / "learner.log").string()));
  const pid_t actor =
      children.Add(testing::Spawn({QS_ACTOR_BIN, "--run", run, "--envs", "2", "--domain=" + D}, (dir / "actor.log").string()));
  const int status = testing::WaitExit(learner, 120s);
  testing::Stop(actor);
  ASSERT_TRUE(ExitedOk(status)) << ReadText(dir / "learner.log");
  const auto metrics = Lines(dir / "runs" / run / "metrics.jsonl");
  ASSERT_EQ(metrics.size(), 1u);
  const RecordingStatus rec = ParseMetricsLine(metrics[0], "metrics.jsonl").recording();
  EXPECT_FALSE(rec.enabled()) << metrics[0];
  EXPECT_FALSE(rec.active()) << metrics[0];
  EXPECT_EQ(rec.chunks(), 0u) << metrics[0];
  EXPECT_FALSE(fs::exists(dir / "runs" / run / "rollouts"));
}

}  // namespace
}  // namespace qs
