#pragma once
// A bounded queue of plan jobs served by a fixed set of solver threads (separate from the I/O
// thread). try_submit refuses when the queue is full: the caller answers busy.
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace dlc::server {

class SolverPool {
 public:
  using Job = std::function<void()>;
  SolverPool(std::size_t threads, std::size_t queue_capacity);
  ~SolverPool();  // stop()
  SolverPool(const SolverPool&) = delete;
  SolverPool& operator=(const SolverPool&) = delete;

  bool try_submit(Job job);  // false when queue_capacity jobs are already waiting, or stopped
  // Stops taking jobs, drops queued ones (returns how many), waits for running ones to finish.
  std::size_t stop();
  std::size_t queue_depth() const;
  std::size_t capacity() const { return capacity_; }
  std::size_t threads() const { return workers_.size(); }

 private:
  void loop();
  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Job> queue_;
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace dlc::server
