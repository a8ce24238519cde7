// SIGINT / SIGTERM -> Participant::RequestShutdown, for the service binaries.
//
// Construct it first thing in main, before any other thread exists: it blocks the two signals
// in the calling thread (so every thread created later inherits the mask) and waits for them in
// a thread of its own with sigwait, which then calls RequestShutdown (not async-signal-safe, so
// it must not run in a signal handler). The destructor stops that thread. signal() tells which
// signal arrived (0 if none).
#pragma once

#include <atomic>
#include <chrono>
#include <thread>

#include "common/transport/participant.h"

namespace qs {

class SignalShutdown {
 public:
  SignalShutdown();
  ~SignalShutdown();
  SignalShutdown(const SignalShutdown&) = delete;
  SignalShutdown& operator=(const SignalShutdown&) = delete;

  // The participant to shut down; may be set after construction, once it exists.
  void Attach(Participant* participant);
  int signal() const { return signal_.load(); }

 private:
  std::atomic<Participant*> participant_{nullptr};
  std::atomic<int> signal_{0};
  std::thread waiter_;
};

// Ends the process with exit_code after timeout if it has not exited by then. For the service
// binaries once everything is saved and acknowledged: with Cyclone DDS 0.10, deleting a reader
// after a remote peer was killed with SIGKILL can block for ever inside dds_delete (seen with
// qs-learner after an actor was killed; docs/reliability.md), and a supervisor waiting for the
// process must not hang with it.
void ExitAfter(std::chrono::milliseconds timeout, int exit_code);

}  // namespace qs
