// transport_peer: the other process of the cross-process transport tests (transport_test.cpp).
//
//   transport_peer echo DOMAIN RUN N                 RolloutChunks on RUN back on RUN-echo
//   transport_peer slow-reader DOMAIN RUN N MS DEPTH takes one chunk every MS ms (queue DEPTH)
//   transport_peer late-weights DOMAIN RUN           the first PolicyWeights it gets, and when
//   transport_peer heartbeat DOMAIN RUN LEASE_S      a Heartbeat every 100 ms until killed
//
// Prints "ready" once its endpoints exist, then one result line; exit 0 on success.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "common/transport/participant.h"
#include "common/transport/reader.h"
#include "common/transport/writer.h"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

void Say(const std::string& line) {
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

int Echo(qs::Participant& p, const qs::TransportConfig& cfg, const std::string& run, int n) {
  qs::Reader<qs::RolloutChunk> in(p, qs::kRolloutTopic, run, cfg);
  qs::Writer<qs::RolloutChunk> out(p, qs::kRolloutTopic, run + "-echo", "echo", cfg);
  if (!out.WaitForReaders(1, 10s)) return Say("no echo reader"), 2;
  Say("ready");
  int echoed = 0;
  const auto deadline = Clock::now() + 20s;
  std::vector<qs::Received<qs::RolloutChunk>> got;
  while (echoed < n && Clock::now() < deadline) {
    got.clear();
    if (in.Take(&got, 1s) != qs::WaitResult::kData) continue;
    for (const auto& r : got) {
      while (!out.Write(r.message)) {
      }
      ++echoed;
    }
  }
  // Reliable delivery of what is queued before the writer goes away with the process.
  const bool acked = out.WaitForAcks(10s);
  Say("echoed " + std::to_string(echoed) + " acked " + std::to_string(acked ? 1 : 0));
  return echoed == n && acked ? 0 : 1;
}

int SlowReader(qs::Participant& p, const qs::TransportConfig& cfg, const std::string& run, int n, int delay_ms) {
  qs::Reader<qs::RolloutChunk> in(p, qs::kRolloutTopic, run, cfg);
  Say("ready");
  int received = 0;
  bool ordered = true;
  uint64_t last_sequence = 0;
  const auto deadline = Clock::now() + 30s;
  std::vector<qs::Received<qs::RolloutChunk>> got;
  while (received < n && Clock::now() < deadline) {
    got.clear();
    if (in.Take(&got, 1s, 1) != qs::WaitResult::kData) continue;
    for (const auto& r : got) {
      ordered = ordered && r.sequence == last_sequence + 1 && r.message.chunk_index() == uint64_t(received);
      last_sequence = r.sequence;
      ++received;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
  }
  Say("received " + std::to_string(received) + " lost " + std::to_string(in.counters().lost) + " ordered " +
      std::to_string(ordered ? 1 : 0));
  return received == n && ordered ? 0 : 1;
}

int LateWeights(qs::Participant& p, const qs::TransportConfig& cfg, const std::string& run) {
  const auto t0 = Clock::now();
  qs::Reader<qs::PolicyWeights> in(p, qs::kWeightsTopic, run, cfg);
  Say("ready");
  std::vector<qs::Received<qs::PolicyWeights>> got;
  if (in.Take(&got, 10s) != qs::WaitResult::kData) return Say("timeout"), 1;
  const long ms = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - t0).count();
  // Anything else that arrives shortly after would be an older version: count it too.
  std::this_thread::sleep_for(200ms);
  in.TakeAvailable(&got);
  Say("version " + std::to_string(got.front().message.version()) + " ms " + std::to_string(ms) + " received " +
      std::to_string(got.size()) + " parameters " + std::to_string(got.front().message.parameters_size()));
  return 0;
}

int Heartbeat(qs::Participant& p, const qs::TransportConfig& cfg, const std::string& run) {
  qs::Writer<qs::Heartbeat> out(p, qs::kStatusTopic, run, "actor-" + std::to_string(getpid()), cfg);
  qs::Heartbeat hb;
  hb.set_run_id(run);
  hb.mutable_actor()->set_pid(getpid());
  hb.mutable_actor()->set_state(qs::STATE_RUNNING);
  bool said = false;
  while (true) {
    (void)out.Write(hb);  // keep-last: never waits
    if (!said) Say("ready"), said = true;
    std::this_thread::sleep_for(100ms);
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 4) return std::fprintf(stderr, "usage: transport_peer MODE DOMAIN RUN ...\n"), 2;
    const std::string mode = argv[1];
    const std::string run = argv[3];
    qs::TransportConfig cfg;
    cfg.set_domain_id(static_cast<uint32_t>(std::stoul(argv[2])));
    if (mode == "slow-reader" && argc >= 7) cfg.set_rollout_queue_depth(std::stoi(argv[6]));
    if (mode == "heartbeat" && argc >= 5) {
      cfg.set_liveliness_lease_s(std::stof(argv[4]));
      cfg.set_heartbeat_period_s(0.1f);
    }
    qs::Participant p(cfg, "transport_peer");
    if (mode == "echo" && argc >= 5) return Echo(p, cfg, run, std::stoi(argv[4]));
    if (mode == "slow-reader" && argc >= 6) return SlowReader(p, cfg, run, std::stoi(argv[4]), std::stoi(argv[5]));
    if (mode == "late-weights") return LateWeights(p, cfg, run);
    if (mode == "heartbeat") return Heartbeat(p, cfg, run);
    std::fprintf(stderr, "transport_peer: bad mode or arguments\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "transport_peer: %s\n", e.what());
    return 3;
  }
}
