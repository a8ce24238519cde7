#include "common/transport/signal_shutdown.h"

#include <pthread.h>
#include <signal.h>
#include <spdlog/spdlog.h>

#include <cstdlib>

namespace qs {

SignalShutdown::SignalShutdown() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGUSR1);  // private: the destructor's wake-up
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  waiter_ = std::thread([this, set] {
    while (true) {
      int sig = 0;
      if (sigwait(&set, &sig) != 0) continue;
      if (sig == SIGUSR1) return;
      signal_.store(sig);
      if (Participant* p = participant_.load()) p->RequestShutdown();
    }
  });
}

SignalShutdown::~SignalShutdown() {
  pthread_kill(waiter_.native_handle(), SIGUSR1);
  waiter_.join();
}

void SignalShutdown::Attach(Participant* participant) {
  participant_.store(participant);
  if (signal_.load() != 0 && participant != nullptr) participant->RequestShutdown();  // arrived before attach
}

void ExitAfter(std::chrono::milliseconds timeout, int exit_code) {
  std::thread([timeout, exit_code] {
    std::this_thread::sleep_for(timeout);
    spdlog::warn("DDS teardown did not finish within {} ms; exiting with {} (all state was saved)", timeout.count(),
                 exit_code);
    spdlog::default_logger()->flush();
    std::_Exit(exit_code);
  }).detach();
}

}  // namespace qs
