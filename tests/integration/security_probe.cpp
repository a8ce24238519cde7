// security_probe: a process that tries to get into a secured run, for SecureNetnsTest
// (secure_netns_test.cpp). It takes the transport flags of every binary (--domain, --profile,
// --peers, --keystore, --identity), so it can be an outsider (no keystore) or a holder of one of
// the run's identities.
//
//   security_probe flood --run R --seconds S [--keystore K --identity I]
//       opens a writer on each of the six topics and, for S seconds, writes garbage on every one
//       (random bytes, empty, a length prefix claiming 2 GB), as the source "learner" on qs/run
//       and qs/weights. Prints "matched_readers N written N topics T": how many readers of the
//       run it reached at most, on the T topics its own access control let it open (all six
//       without a keystore).
//   security_probe sniff --run R --seconds S [--keystore K --identity I]
//       reads the six topics (those it may) for S seconds. Prints "matched_writers N received N
//       topics T".
//   security_probe write --run R --topic T [--keystore K --identity I]
//       opens a writer on topic T (qs/run, qs/weights, ...). Prints "allowed" (exit 0) or
//       "refused: <error>" (exit 3).
//   security_probe listen --run R --seconds S [--keystore K --identity I]
//       reads qs/metrics for up to S seconds; prints "received N" once one arrives or at the end.
//
// Exit 0 unless stated; 1 for a bad command line or a participant that could not be created.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "common/cli.h"
#include "common/error.h"
#include "common/transport/dds_check.h"
#include "common/transport/envelope_endpoint.h"
#include "common/transport/participant.h"
#include "common/transport/reader.h"
#include "common/transport/transport_flags.h"

namespace qs {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

constexpr Channel kChannels[] = {Channel::kRun,     Channel::kRollout, Channel::kWeights,
                                 Channel::kMetrics, Channel::kEpisode, Channel::kStatus};

std::string Garbage(std::mt19937_64& rng, int kind) {
  switch (kind % 3) {
    case 0: {
      std::string b(1 + rng() % 2000, '\0');
      for (char& c : b) c = static_cast<char>(rng());
      return b;
    }
    case 1: return "";
    default: return std::string("\x0a\x80\x80\x80\x80\x08", 6) + "abcd";  // field 1 claiming 2 GB
  }
}

// Writers and readers live in separate processes (flood, sniff): within one participant they
// would match each other, and what the run did would be hidden behind that.
int Flood(Participant& p, const TransportConfig& tc, const std::string& run, double seconds) {
  std::vector<std::unique_ptr<EnvelopeWriter>> writers;
  for (Channel c : kChannels) {
    const bool learners = c == Channel::kRun || c == Channel::kWeights;
    try {
      writers.push_back(std::make_unique<EnvelopeWriter>(p, c, run, learners ? "learner" : "actor-0", tc));
    } catch (const TransportError&) {  // an identity's own access control: the topics it may not write
    }
  }
  std::mt19937_64 rng(14);
  uint64_t written = 0;
  int max_readers = 0;
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  for (int i = 0; Clock::now() < end; ++i) {
    for (auto& w : writers) {
      const std::string g = Garbage(rng, i);
      if (w->Write(reinterpret_cast<const uint8_t*>(g.data()), g.size())) ++written;
      max_readers = std::max(max_readers, w->matched_readers());
    }
    std::this_thread::sleep_for(50ms);
  }
  std::printf("matched_readers %d written %llu topics %zu\n", max_readers, static_cast<unsigned long long>(written),
              writers.size());
  return 0;
}

int Sniff(Participant& p, const TransportConfig& tc, const std::string& run, double seconds) {
  std::vector<std::unique_ptr<EnvelopeReader>> readers;
  for (Channel c : kChannels) {
    try {
      readers.push_back(std::make_unique<EnvelopeReader>(p, c, run, tc));
    } catch (const TransportError&) {  // as in Flood
    }
  }
  int max_writers = 0;
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    for (auto& r : readers) {
      r->TakeEach(256, [](const EnvelopeView&) {});
      max_writers = std::max(max_writers, r->matched_writers());
    }
    std::this_thread::sleep_for(50ms);
  }
  uint64_t received = 0;
  for (auto& r : readers) received += r->counters().received;  // empty and garbage ones included
  std::printf("matched_writers %d received %llu topics %zu\n", max_writers, static_cast<unsigned long long>(received),
              readers.size());
  return 0;
}

int Write(Participant& p, const TransportConfig& tc, const std::string& run, const std::string& topic) {
  for (Channel c : kChannels) {
    if (topic != TopicName(c)) continue;
    try {
      EnvelopeWriter w(p, c, run, "probe", tc);
    } catch (const std::exception& e) {
      std::printf("refused: %s\n", e.what());
      return 3;
    }
    std::printf("allowed\n");
    return 0;
  }
  throw ConfigError("--topic " + topic + ": not a quadsearch topic");
}

int Listen(Participant& p, const TransportConfig& tc, const std::string& run, double seconds) {
  Reader<TrainingMetrics> metrics(p, kMetricsTopic, run, tc);
  std::vector<Received<TrainingMetrics>> got;
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (got.empty() && Clock::now() < end) (void)metrics.Take(&got, 200ms);  // the loop's conditions decide
  std::printf("received %zu\n", got.size());
  return 0;
}

int Main(int argc, char** argv) {
  CommandLine cli("security_probe", "tries to get into a secured run (tests only)");
  cli.AddFlag("--run", "R", "the run (partition)");
  cli.AddFlag("--seconds", "S", "how long", "5");
  cli.AddFlag("--topic", "T", "write: the topic");
  AddTransportFlags(&cli);
  cli.Parse(argc, argv);
  if (cli.help() || cli.positional().size() != 1 || !cli.Has("--run")) {
    std::cout << cli.Usage() << "positional: flood | sniff | write | listen\n";
    return cli.help() ? 0 : 1;
  }
  TransportConfig tc;
  tc.set_write_timeout_ms(100);  // a garbage write that finds no room is skipped, not waited on
  ApplyTransportFlags(cli, &tc);
  Participant p(tc, "security_probe", SecurityFromFlags(cli, ""));
  const std::string mode = cli.positional()[0], run = cli.Get("--run");
  if (mode == "flood") return Flood(p, tc, run, cli.GetDouble("--seconds"));
  if (mode == "sniff") return Sniff(p, tc, run, cli.GetDouble("--seconds"));
  if (mode == "write") return Write(p, tc, run, cli.Get("--topic"));
  if (mode == "listen") return Listen(p, tc, run, cli.GetDouble("--seconds"));
  throw ConfigError(mode + ": not flood, sniff, write or listen");
}

}  // namespace
}  // namespace qs

int main(int argc, char** argv) { return qs::RunMain("security_probe", qs::Main, argc, argv); }
