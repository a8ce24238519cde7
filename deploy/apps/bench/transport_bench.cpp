// qs-bench transport: RolloutChunk throughput over loopback DDS beside ddsperf (docs/design.md §6),
// and across a shaped link between two network-namespace hosts.
//
//   qs-bench transport [--size BYTES] [--seconds S] [--reps N] [--profile P] [--domain D]
//                      [--policy DIR [--codec none|zstd|both] [--envs K] [--batches N]]
//                      [--link-rate RATE]
//
// One writer process publishes RolloutChunks (Writer<RolloutChunk>: protobuf serialisation,
// envelope, keep-all reliable rollout QoS) as fast as back-pressure lets it; one reader process
// takes them (Reader<RolloutChunk>: take, protobuf parse) and counts what arrives in a window of
// --seconds after a 0.5 s warm-up. Both are children of this process (re-executed with --role).
// In the same repetition, ddsperf (cyclonedds-tools) runs "pub size B" and "sub" with the same
// Cyclone configuration (CYCLONEDDS_URI = the profile's text) and the same sample size; its rate
// is taken from the sub's per-second totals, skipping the first second. The order alternates
// between repetitions, so that load from other processes falls on both alike.
//
// --size picks the chunk: L = round(size / (3 * 84 * 84)) steps of full-size observations with
// every per-step field filled; the default 1354752 gives L = 64, the thesis's sequence length
// (a 1.36 MB chunk).
// Figures: throughput (MB/s, 1 MB = 1e6 bytes, payload bytes), chunks_per_s, and the ddsperf
// throughput; medians over --reps; the ratio is the median of the per-repetition ratios.
//
// --policy models/NAME sends the chunks of a real run instead: the writer first collects --batches
// batches of seq_len steps on --envs envs with that folder's weights and config (as qs-actor does),
// then sends their rows over and over, encoded with each --codec (default both: raw and zstd at the
// config's level, alternating within a repetition). Figures per codec: throughput, chunks/s,
// bytes per chunk and env_steps_per_s, the env steps per second of chunks the link carries; the
// zstd line's ratio is against raw. No ddsperf then: its samples are not these chunks.
//
// --secure also runs every codec with DDS Security (a keystore made by qs-keys in a temporary
// folder: the writer is identity actor-0, the reader learner; the shipped governance encrypts
// qs/rollout with origin authentication), alternating with the plain runs in each repetition, and
// reports the secured figures with their ratio to the plain ones (medians of per-repetition ratios).
//
// --link-rate RATE (tc's notation, e.g. 1gbit; needs root) puts the writer and the reader on two
// network-namespace hosts of a LAN (tests/integration/netns.h, as the multi-host tests do) with
// the multihost profile, and shapes the writer's host's link to RATE both ways with the tbf qdisc:
// an actor host on a real Ethernet link to the learner's host.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/cli.h"
#include "common/config/run_config.h"
#include "common/config/text_config.h"
#include "common/host.h"
#include "common/io/temp_dir.h"              // --secure: the keystore's folder
#include "common/rollout/obs_codec.h"
#include "common/rollout/rollout_chunk.h"
#include "common/transport/participant.h"
#include "common/transport/reader.h"
#include "common/transport/transport_config.h"
#include "common/transport/writer.h"
#include "deploy/apps/bench/bench_cli.h"
#include "deploy/apps/bench/benches.h"
#include "deploy/apps/bench/netns_lan.h"  // the namespace LAN of the multi-host tests, for --link-rate
#include "deploy/apps/bench/report.h"
#include "deploy/apps/bench/run_chunks.h"

extern char** environ;

namespace qs::bench {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

constexpr int kObsSize = 84, kObsChannels = 3;
constexpr double kWarmupS = 0.5;

// A child process whose stdout (and stderr) we read to the end once it exits.
class Child {
 public:
  Child(const std::vector<std::string>& argv, const std::vector<std::string>& extra_env) {
    int fds[2];
    if (pipe(fds) != 0) throw IoError(std::string("pipe: ") + std::strerror(errno));
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
    posix_spawn_file_actions_addclose(&actions, fds[0]);
    std::vector<std::string> env_strings = extra_env;
    for (char** e = environ; *e; ++e) env_strings.emplace_back(*e);  // ours first: they win
    std::vector<char*> env, args;
    for (std::string& s : env_strings) env.push_back(s.data());
    env.push_back(nullptr);
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const int rc = posix_spawnp(&pid_, args[0], &actions, nullptr, args.data(), env.data());
    posix_spawn_file_actions_destroy(&actions);
    close(fds[1]);
    if (rc != 0) {
      close(fds[0]);
      throw IoError("cannot run " + argv[0] + ": " + std::strerror(rc));
    }
    fd_ = fds[0];
  }
  ~Child() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (fd_ >= 0) close(fd_);
  }
  // Reads all output until the child closes it or the timeout passes (then kills it); returns
  // the output and sets *exit_code (-1: killed or died of a signal).
  std::string Finish(std::chrono::seconds timeout, int* exit_code) {
    std::string out;
    const auto deadline = Clock::now() + timeout;
    while (true) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
      if (left <= 0) {
        kill(pid_, SIGKILL);
        break;
      }
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, static_cast<int>(left)) <= 0) continue;
      char buf[4096];
      const ssize_t n = read(fd_, buf, sizeof buf);
      if (n <= 0) break;
      out.append(buf, static_cast<size_t>(n));
    }
    int status = 0;
    rusage ru{};
    wait4(pid_, &status, 0, &ru);
    pid_ = -1;
    *exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    cpu_s_ = ru.ru_utime.tv_sec + ru.ru_utime.tv_usec * 1e-6 + ru.ru_stime.tv_sec + ru.ru_stime.tv_usec * 1e-6;
    return out;
  }
  double cpu_seconds() const { return cpu_s_; }  // user + system, after Finish

 private:
  pid_t pid_ = -1;
  int fd_ = -1;
  double cpu_s_ = 0;
};

RolloutChunk MakeChunk(int steps) {
  std::mt19937 rng(1);
  RolloutChunk c;
  c.set_run_id("bench");
  c.set_num_steps(steps);
  c.set_lstm_hidden(256);
  std::string obs(size_t(steps) * kObsChannels * kObsSize * kObsSize, '\0');
  for (char& b : obs) b = static_cast<char>(rng() & 0xff);  // incompressible, as images are
  c.set_observations(obs);
  for (int t = 0; t < steps; ++t) {
    for (int k = 0; k < 9; ++k) c.add_action_vectors(0.1f * k);
    c.add_episode_starts(t == 0);
    c.add_episode_ids(1);
    c.add_actions(t % 6);
    c.add_log_probs(-1.7f);
    c.add_values(0.3f);
    c.add_rewards(0.01f);
    c.add_terminated(false);
    c.add_truncated(false);
    c.add_truncation_values(0.0f);
  }
  for (int i = 0; i < 256; ++i) c.add_initial_h(0.01f * i), c.add_initial_c(-0.01f * i);
  return c;
}

struct Options {
  long size = 1354752;  // 64 steps x 3 x 84 x 84: one thesis-shaped chunk
  double seconds = 2.0;
  int reps = 5;
  uint32_t domain = 0;
  std::string profile = "local";
  int queue_depth = TransportConfig().rollout_queue_depth();
  std::string role, run;
  int steps = 0;
  std::string policy;  // a model folder: chunks of its real run instead of random bytes
  std::string codec = "both";
  int envs = 8, batches = 2;
  std::string link_rate;  // "" : loopback; else two shaped namespace hosts
  std::string peers;      // the writer's and reader's --peers on the namespace LAN
  bool secure = false;    // also measure with DDS Security
  std::string keystore, identity;  // a role's security (--keystore, --identity): "" plain
};

TransportConfig BenchTransport(const Options& o) {
  TransportConfig cfg;
  cfg.set_domain_id(o.domain);
  cfg.set_profile(o.profile);
  cfg.set_rollout_queue_depth(o.queue_depth);
  cfg.set_peers(o.peers);
  return cfg;
}

// The run config of a model folder (its config.pbtxt), checked.
RunConfig PolicyRunConfig(const std::string& dir) {
  RunConfig cfg;
  LoadConfigFile(dir + "/config.pbtxt", &cfg);
  ValidateRunConfig(cfg);
  return cfg;
}

// The chunks the writer sends: the rows of a real run's batches encoded with codec, or one chunk
// of o.steps random (incompressible) steps.
std::vector<RolloutChunk> WriterChunks(const Options& o, const std::string& codec) {
  if (o.policy.empty()) return {MakeChunk(o.steps)};
  RunConfig cfg = PolicyRunConfig(o.policy);
  cfg.mutable_transport()->set_obs_codec(codec);
  const ObsEncoding encoding = ObsEncodingOf(cfg.transport());
  const CollectedRollouts run = CollectRollouts(cfg, o.policy + "/weights.pb", o.envs, o.batches);
  std::vector<RolloutChunk> chunks;
  for (const RolloutBatch& b : run.batches)
    for (int64_t e = 0; e < b.envs; ++e) ChunkFromBatchRow(b, e, encoding, &chunks.emplace_back());
  return chunks;
}

// --role writer: publish until the reader has gone (or a generous deadline).
int RunWriter(const Options& o) {
  const TransportConfig cfg = BenchTransport(o);
  Participant p(cfg, "qs-bench-writer", {o.keystore, o.identity});
  Writer<RolloutChunk> writer(p, kRolloutTopic, o.run, "bench-writer", cfg);
  std::vector<RolloutChunk> chunks = WriterChunks(o, o.codec);
  if (!writer.WaitForReaders(1, 20s)) throw IoError("writer: no reader within 20 s");
  const auto deadline = Clock::now() + std::chrono::duration<double>(o.seconds + kWarmupS + 20);
  uint64_t written = 0, timeouts = 0;
  while (Clock::now() < deadline) {
    RolloutChunk& chunk = chunks[written % chunks.size()];
    chunk.set_chunk_index(written);
    if (!writer.Write(chunk)) {
      ++timeouts;
    } else if (++written % 8 == 0 && writer.matched_readers() == 0) {
      break;  // the reader has its window and left
    }
  }
  std::printf("written %llu timeouts %llu\n", (unsigned long long)written, (unsigned long long)timeouts);
  return 0;
}

// --role reader: count what arrives in [first + warm-up, first + warm-up + seconds).
int RunReader(const Options& o) {
  const TransportConfig cfg = BenchTransport(o);
  Participant p(cfg, "qs-bench-reader", {o.keystore, o.identity});
  Reader<RolloutChunk> reader(p, kRolloutTopic, o.run, cfg);
  std::vector<Received<RolloutChunk>> got;
  // The writer may first collect a real run's chunks (--policy): seconds, on a loaded machine more.
  if (reader.Take(&got, 60s, 1) != WaitResult::kData) throw IoError("reader: nothing within 60 s");
  const auto first = Clock::now();
  const auto start = first + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(kWarmupS));
  const auto end = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.seconds));
  uint64_t samples = 0, bytes = 0, steps = 0, taken = 1;
  while (Clock::now() < end) {
    reader.Recycle(&got);  // as a learner would: reuse the chunks' buffers
    if (reader.Take(&got, end - Clock::now(), 16) != WaitResult::kData) continue;
    taken += got.size();
    const auto now = Clock::now();
    if (now < start || now >= end) continue;
    for (const auto& r : got) {
      ++samples;
      bytes += r.message.ByteSizeLong();
      steps += static_cast<uint64_t>(r.message.num_steps());
    }
  }
  const double secs = std::chrono::duration<double>(end - start).count();
  const ReaderCounters c = reader.counters();
  std::printf("samples %llu bytes %llu seconds %.6f lost %llu malformed %llu rejected %llu taken %llu steps %llu\n",
              (unsigned long long)samples, (unsigned long long)bytes, secs, (unsigned long long)c.lost,
              (unsigned long long)c.malformed(), (unsigned long long)reader.rejected(), (unsigned long long)taken,
              (unsigned long long)steps);
  return 0;
}

struct Rate {
  double mb_per_s = 0, samples_per_s = 0;
  double steps_per_s = 0, bytes_per_sample = 0;  // env steps the chunks carry; mean chunk size
  double cpu_ms_per_sample = 0;  // both processes, user + system, over their whole life
  uint64_t rejected = 0;         // samples the reader's full cache refused (retransmitted later)
  uint64_t lost = 0;
  bool ok = false;
};

// The namespace host of each role with --link-rate: the writer is the (shaped) actor host.
constexpr int kWriterHost = 0, kReaderHost = 1;

Rate RunOurs(const Options& o, const std::string& run, const std::string& codec, const NetnsLan* lan,
             bool secured = false) {
  const std::string exe = SelfExecutable();
  auto args = [&](const char* role, int host) {
    std::vector<std::string> a{exe, "transport", "--role", role, "--run", run, "--domain",
                               std::to_string(o.domain), "--profile", o.profile, "--queue-depth",
                               std::to_string(o.queue_depth), "--seconds",
                               std::to_string(o.seconds), "--chunk-steps", std::to_string(o.steps)};
    if (secured) {
      a.insert(a.end(), {"--keystore", o.keystore, "--identity", std::string(role) == "writer" ? "actor-0" : "learner"});
    }
    if (!o.policy.empty()) {
      a.insert(a.end(), {"--policy", o.policy, "--codec", codec, "--envs", std::to_string(o.envs), "--batches",
                         std::to_string(o.batches)});
    }
    if (!lan) return a;
    a.insert(a.end(), {"--peers", lan->peers_of(host)});
    // The multihost profile's interface and learner host (docs/transport.md): the reader's host.
    return lan->Command(host, {"QS_DDS_INTERFACE=eth0", "QS_DDS_LEARNER_HOST=" + lan->address(kReaderHost)}, a);
  };
  Child reader(args("reader", kReaderHost), {});
  Child writer(args("writer", kWriterHost), {});
  int rc_reader = 0, rc_writer = 0;
  const auto timeout = std::chrono::seconds(static_cast<int>(o.seconds + 60));
  const std::string out = reader.Finish(timeout, &rc_reader);
  const std::string wout = writer.Finish(timeout, &rc_writer);
  Rate r;
  unsigned long long samples = 0, bytes = 0, lost = 0, malformed = 0;
  double secs = 0;
  const char* line = std::strstr(out.c_str(), "samples ");
  if (rc_reader != 0 || rc_writer != 0 || !line ||
      std::sscanf(line, "samples %llu bytes %llu seconds %lf lost %llu malformed %llu", &samples, &bytes, &secs, &lost,
                  &malformed) != 5 || secs <= 0) {
    std::fprintf(stderr, "qs-bench transport: our run failed (reader %d, writer %d):\n%s%s", rc_reader, rc_writer,
                 out.c_str(), wout.c_str());
    return r;
  }
  r.mb_per_s = bytes / secs / 1e6;
  r.samples_per_s = samples / secs;
  r.bytes_per_sample = samples > 0 ? double(bytes) / double(samples) : 0;
  r.lost = lost + malformed;
  unsigned long long taken = 0, rejected = 0, steps = 0;
  if (std::sscanf(std::strstr(line, "rejected"), "rejected %llu taken %llu steps %llu", &rejected, &taken, &steps) ==
          3 && taken > 0) {
    r.cpu_ms_per_sample = 1e3 * (reader.cpu_seconds() + writer.cpu_seconds()) / double(taken);
  }
  r.steps_per_s = steps / secs;
  r.rejected = rejected;
  r.ok = true;
  return r;
}

// ddsperf sub prints "[pid] T  size S total N lost L delta ..." about once per second.
Rate RunDdsperf(const Options& o, size_t sample_bytes, const std::string& cyclone_config) {
  const std::string dur = std::to_string(static_cast<int>(std::ceil(o.seconds + kWarmupS)) + 2);
  const std::string domain = std::to_string(o.domain);
  const std::vector<std::string> env = {"CYCLONEDDS_URI=" + cyclone_config};
  Child sub({"ddsperf", "-i", domain, "-D", dur, "sub"}, env);
  Child pub({"ddsperf", "-i", domain, "-D", dur, "pub", "size", std::to_string(sample_bytes)}, env);
  int rc_sub = 0, rc_pub = 0;
  const auto timeout = std::chrono::seconds(static_cast<int>(o.seconds + 60));
  const std::string out = sub.Finish(timeout, &rc_sub);
  pub.Finish(timeout, &rc_pub);
  std::vector<std::pair<double, double>> points;  // (time, total samples)
  double size = 0;
  unsigned long long lost_total = 0;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    const size_t at = line.find("  size ");
    if (at == std::string::npos) continue;
    double t = 0, s = 0, total = 0;
    unsigned long long lost = 0;
    if (std::sscanf(line.c_str(), "[%*d] %lf", &t) != 1) continue;
    if (std::sscanf(line.c_str() + at, "  size %lf total %lf lost %llu", &s, &total, &lost) != 3) continue;
    points.emplace_back(t, total);
    size = s;
    lost_total = lost;
  }
  Rate r;
  if (points.size() < 3) {
    std::fprintf(stderr, "qs-bench transport: ddsperf gave too few reports (sub %d, pub %d):\n%s", rc_sub, rc_pub,
                 out.c_str());
    return r;
  }
  // The first report includes discovery and start-up: measure from it to the last.
  const auto& a = points.front();
  const auto& b = points.back();
  if (points.back().second > 0) r.cpu_ms_per_sample = 1e3 * (sub.cpu_seconds() + pub.cpu_seconds()) / points.back().second;
  r.samples_per_s = (b.second - a.second) / (b.first - a.first);
  r.mb_per_s = r.samples_per_s * size / 1e6;
  r.lost = lost_total;
  r.ok = r.samples_per_s > 0;
  return r;
}

long ReadSysctl(const char* path) {
  std::ifstream in(path);
  long v = -1;
  in >> v;
  return v;
}

}  // namespace

int RunTransportBench(const std::vector<std::string>& args) {
  CommandLine cli("qs-bench transport", "RolloutChunk throughput, one writer process to one reader process, beside ddsperf.");
  cli.AddFlag("--size", "BYTES", "chunk size: round(BYTES / 21168) steps of 3x84x84 observations", "1354752");
  cli.AddFlag("--seconds", "S", "measuring window per repetition", "2");
  cli.AddFlag("--reps", "N", "repetitions, alternating ours and ddsperf", "5");
  cli.AddFlag("--profile", "P", "transport.profile: local, multihost, env, a file or XML", "local");
  cli.AddFlag("--domain", "D", "DDS domain id (unless given: 200 + pid % 30)");
  cli.AddFlag("--queue-depth", "N", "transport.rollout_queue_depth", std::to_string(TransportConfig().rollout_queue_depth()));
  cli.AddFlag("--policy", "DIR", "a model folder (weights.pb, config.pbtxt): send the chunks of its real run, no ddsperf");
  cli.AddFlag("--codec", "C", "with --policy: none, zstd or both", "both");
  cli.AddFlag("--envs", "K", "with --policy: envs of the collecting actor", "8");
  cli.AddFlag("--batches", "N", "with --policy: batches of seq_len steps collected", "2");
  cli.AddFlag("--link-rate", "RATE", "writer and reader on two network-namespace hosts, the writer's link shaped to RATE "
              "both ways (tc tbf, e.g. 1gbit; needs root); the multihost profile, no ddsperf");
  cli.AddSwitch("--secure", "also every codec with DDS Security (a temporary qs-keys keystore), alternating with the "
                "plain runs; the secured figures with their ratio to plain");
  // The writer and reader processes are this binary started again with these (not for users).
  cli.AddFlag("--role", "R", "internal: writer | reader");
  cli.AddFlag("--run", "NAME", "internal: the run id the two processes share");
  cli.AddFlag("--chunk-steps", "N", "internal: steps per chunk");
  cli.AddFlag("--peers", "LIST", "internal: unicast peers on the namespace LAN");
  cli.AddFlag("--keystore", "DIR", "internal: the keystore of a secured run");
  cli.AddFlag("--identity", "NAME", "internal: this process's identity in it");
  if (!ParseSubcommand(&cli, args)) return 0;
  Options o;
  o.size = static_cast<long>(cli.GetU64("--size"));
  o.seconds = cli.GetDouble("--seconds");
  o.reps = cli.GetInt("--reps");
  o.profile = cli.Get("--profile");
  o.domain = cli.Has("--domain") ? static_cast<uint32_t>(cli.GetU64("--domain")) : 200 + static_cast<uint32_t>(getpid()) % 30;
  o.queue_depth = cli.GetInt("--queue-depth");
  if (cli.Has("--policy")) o.policy = cli.Get("--policy");
  o.codec = cli.Get("--codec");
  o.envs = cli.GetInt("--envs");
  o.batches = cli.GetInt("--batches");
  if (cli.Has("--link-rate")) o.link_rate = cli.Get("--link-rate");
  o.secure = cli.GetSwitch("--secure");
  if (cli.Has("--role")) o.role = cli.Get("--role");
  if (cli.Has("--run")) o.run = cli.Get("--run");
  if (cli.Has("--chunk-steps")) o.steps = cli.GetInt("--chunk-steps");
  if (cli.Has("--peers")) o.peers = cli.Get("--peers");
  if (cli.Has("--keystore")) o.keystore = cli.Get("--keystore");
  if (cli.Has("--identity")) o.identity = cli.Get("--identity");
  RequireRange("--seconds", o.seconds, 0.2, 600.0);
  RequireRange("--reps", o.reps, 1, 1000);
  RequireRange("--size", o.size, 1L, 1L << 30);
  RequireRange("--envs", o.envs, 1, 256);
  RequireRange("--batches", o.batches, 1, 100);
  if (o.role == "writer") return RunWriter(o);
  if (o.role == "reader") return RunReader(o);
  if (!o.role.empty()) throw ConfigError("--role = " + o.role + ": writer or reader");
  if (o.codec != "none" && o.codec != "zstd" && o.codec != "both") {
    throw ConfigError("--codec = " + o.codec + ": none, zstd or both");
  }
  if (o.policy.empty() && o.codec == "zstd") {
    throw ConfigError("--codec zstd needs --policy: random observations do not compress");
  }
  // Only the chunks of a real run compress; without --policy every codec is "none".
  std::vector<std::string> codecs = {"none"};
  if (!o.policy.empty() && o.codec == "both") codecs = {"none", "zstd"};
  if (!o.policy.empty() && o.codec == "zstd") codecs = {"zstd"};
  if (!o.policy.empty()) o.steps = static_cast<int>(PolicyRunConfig(o.policy).ppo().seq_len());  // fails early

  std::unique_ptr<NetnsLan> lan;
  if (!o.link_rate.empty()) {
    std::string why;
    lan = NetnsLan::Create(NetnsPrefix("bench"), 2, &why);
    if (!lan) throw ConfigError("--link-rate: " + why);
    if (!lan->ShapeLink(kWriterHost, o.link_rate, &why)) throw ConfigError("--link-rate " + o.link_rate + ": " + why);
    o.profile = "multihost";
  }
  const bool with_ddsperf = o.policy.empty() && !lan;

  const long step_bytes = kObsChannels * kObsSize * kObsSize;
  if (o.policy.empty()) o.steps = std::max(1L, std::lround(double(o.size) / step_bytes));
  const size_t sample_bytes = MakeChunk(o.steps).ByteSizeLong();
  TransportConfig cfg = BenchTransport(o);
  const std::string cyclone_config = CycloneConfig(cfg);
  const long rmem_max = ReadSysctl("/proc/sys/net/core/rmem_max");
  const long wmem_max = ReadSysctl("/proc/sys/net/core/wmem_max");

  // --secure: one keystore for all repetitions, removed at the end.
  std::unique_ptr<io::TempDir> keystore_dir;
  if (o.secure) {
    keystore_dir = std::make_unique<io::TempDir>();
    o.keystore = keystore_dir->path() + "/keystore";
    std::string out;
    if (RunToCompletion({SelfDirectory() + "/qs-keys", "run", o.keystore, "--actors", "1"}, &out) != 0) {
      throw IoError("--secure: qs-keys could not make a keystore: " + out);
    }
  }
  std::vector<std::string> variants = codecs;  // what each repetition runs: codecs, then secured ones
  if (o.secure) {
    for (const std::string& c : codecs) variants.push_back(c + "-secured");
  }

  std::map<std::string, std::vector<Rate>> ours;  // per variant, one per repetition
  std::vector<double> theirs_mb, ratios;
  for (int rep = 0; rep < o.reps; ++rep) {
    // Alternate the order between repetitions, so that load from other processes falls on all alike.
    std::vector<std::string> order = variants;
    if (with_ddsperf) order.push_back("ddsperf");
    if (rep % 2 == 1) std::reverse(order.begin(), order.end());
    Rate theirs;
    for (const std::string& what : order) {
      if (what == "ddsperf") {
        theirs = RunDdsperf(o, sample_bytes, cyclone_config);
        continue;
      }
      const std::string run = "bench-" + std::to_string(getpid()) + "-" + std::to_string(rep) + "-" + what;
      const bool secured = what.size() > 8 && what.compare(what.size() - 8, 8, "-secured") == 0;
      const Rate r = RunOurs(o, run, secured ? what.substr(0, what.size() - 8) : what, lan.get(), secured);
      std::fprintf(stderr, "rep %d %s: %.1f MB/s (%.1f chunks/s, %.0f env steps/s, %.0f B/chunk, %.2f cpu-ms/chunk, %llu rejected)\n",
                   rep, what.c_str(), r.mb_per_s, r.samples_per_s, r.steps_per_s, r.bytes_per_sample,
                   r.cpu_ms_per_sample, (unsigned long long)r.rejected);
      if (!r.ok) throw IoError("our writer/reader pair failed (see above)");
      ours[what].push_back(r);
    }
    if (with_ddsperf) {
      std::fprintf(stderr, "rep %d ddsperf: %.1f MB/s (%.2f cpu-ms/sample)\n", rep, theirs.mb_per_s,
                   theirs.cpu_ms_per_sample);
      if (theirs.ok) {
        theirs_mb.push_back(theirs.mb_per_s);
        ratios.push_back(ours["none"].back().mb_per_s / theirs.mb_per_s);
      }
    }
  }
  auto median_of = [&](const std::string& codec, double Rate::*field) {
    std::vector<double> v;
    for (const Rate& r : ours[codec]) v.push_back(r.*field);
    return Median(v);
  };
  uint64_t lost = 0;
  for (const auto& [codec, rates] : ours)
    for (const Rate& r : rates) lost += r.lost;
  char extra_c[512];
  std::snprintf(extra_c, sizeof extra_c,
                "\"sample_bytes\": %zu, \"steps\": %d, \"profile\": \"%s\", \"rmem_max\": %ld, \"wmem_max\": %ld, "
                "\"link_rate\": \"%s\", \"policy\": \"%s\"",
                sample_bytes, o.steps, Escape(o.profile).c_str(), rmem_max, wmem_max,
                Escape(o.link_rate.empty() ? "loopback" : o.link_rate).c_str(), Escape(o.policy).c_str());
  const std::string extra = extra_c;
  if (o.policy.empty()) {
    const bool have_baseline = !theirs_mb.empty();
    Print({"transport", "throughput", "MB/s", median_of("none", &Rate::mb_per_s),
           have_baseline ? "ddsperf_throughput" : "", have_baseline ? Median(ratios) : 0, o.reps, extra});
    Print({"transport", "chunks_per_s", "chunks/s", median_of("none", &Rate::samples_per_s), "", 0, o.reps, extra});
    if (have_baseline) {
      Print({"transport", "ddsperf_throughput", "MB/s", Median(theirs_mb), "", 0, static_cast<int>(theirs_mb.size()),
             extra});
    }
  } else {
    // Per codec; zstd's ratios are the medians of its per-repetition ratios to raw.
    for (const std::string& codec : codecs) {
      const std::string name = codec == "none" ? "raw" : codec;
      const bool vs_raw = codec != "none" && ours.count("none");
      auto ratio_to_raw = [&](double Rate::*field) {
        std::vector<double> v;
        for (size_t i = 0; i < ours[codec].size(); ++i) v.push_back(ours[codec][i].*field / ours["none"][i].*field);
        return Median(v);
      };
      Print({"transport", "chunk_bytes_" + name, "bytes", median_of(codec, &Rate::bytes_per_sample),
             vs_raw ? "chunk_bytes_raw" : "", vs_raw ? ratio_to_raw(&Rate::bytes_per_sample) : 0, 0, extra});
      Print({"transport", "throughput_" + name, "MB/s", median_of(codec, &Rate::mb_per_s), "", 0, o.reps, extra});
      Print({"transport", "chunks_per_s_" + name, "chunks/s", median_of(codec, &Rate::samples_per_s), "", 0, o.reps,
             extra});
      Print({"transport", "env_steps_per_s_" + name, "steps/s", median_of(codec, &Rate::steps_per_s),
             vs_raw ? "env_steps_per_s_raw" : "", vs_raw ? ratio_to_raw(&Rate::steps_per_s) : 0, o.reps, extra});
    }
  }
  // Secured against plain, per codec: medians of the per-repetition ratios (the two ran side by side).
  for (const std::string& codec : o.secure ? codecs : std::vector<std::string>{}) {
    const std::string name = o.policy.empty() ? "" : (codec == "none" ? "_raw" : "_" + codec);
    const std::string secured = codec + "-secured";
    auto ratio_to_plain = [&](double Rate::*field) {
      std::vector<double> v;
      for (size_t i = 0; i < ours[secured].size(); ++i) v.push_back(ours[secured][i].*field / ours[codec][i].*field);
      return Median(v);
    };
    Print({"transport", "throughput_secured" + name, "MB/s", median_of(secured, &Rate::mb_per_s), "throughput" + name,
           ratio_to_plain(&Rate::mb_per_s), o.reps, extra});
    Print({"transport", "chunks_per_s_secured" + name, "chunks/s", median_of(secured, &Rate::samples_per_s),
           "chunks_per_s" + name, ratio_to_plain(&Rate::samples_per_s), o.reps, extra});
    Print({"transport", "cpu_ms_per_chunk" + name, "ms", median_of(codec, &Rate::cpu_ms_per_sample), "", 0, o.reps,
           extra});
    Print({"transport", "cpu_ms_per_chunk_secured" + name, "ms", median_of(secured, &Rate::cpu_ms_per_sample),
           "cpu_ms_per_chunk" + name, ratio_to_plain(&Rate::cpu_ms_per_sample), o.reps, extra});
  }
  Print({"transport", "lost_or_malformed", "chunks", static_cast<double>(lost), "", 0, 0, extra});
  return 0;
}

}  // namespace qs::bench
