// A fixed pool of worker threads running blocking parallel-for loops.
//
// ParallelFor(n, fn) calls fn(i) for every i in [0, n) across the workers and the calling thread,
// and returns when all calls have finished; the first exception thrown by fn is rethrown in the
// caller after the loop completes. One ParallelFor at a time per pool (calls are serialised by a
// mutex). A pool of 0 threads runs everything on the caller.
#pragma once

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace qs {

class ThreadPool {
 public:
  explicit ThreadPool(int num_threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int num_threads() const { return static_cast<int>(workers_.size()); }
  void ParallelFor(int n, const std::function<void(int)>& fn);

 private:
  void WorkerLoop();
  void Drain(std::unique_lock<std::mutex>& lock);  // runs items until none are left

  std::vector<std::thread> workers_;
  std::mutex call_mutex_;  // serialises ParallelFor calls
  std::mutex mutex_;
  std::condition_variable wake_, finished_;
  const std::function<void(int)>* fn_ = nullptr;
  int n_ = 0, next_ = 0, active_ = 0;
  unsigned generation_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace qs
