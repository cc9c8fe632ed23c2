#pragma once
// A minimal persistent thread pool for data-parallel loops (one call per DE generation, tens of
// short tasks): workers are created once and woken per call, the caller works too, and indices are
// handed out through an atomic counter so uneven task costs balance themselves.
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace dlc::optim {

class ThreadPool {
 public:
  // threads counts the calling thread: ThreadPool(1) has no workers and runs everything inline;
  // 0 means std::thread::hardware_concurrency() (at least 1).
  explicit ThreadPool(std::size_t threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  std::size_t size() const { return workers_.size() + 1; }

  // Calls body(i) once for every i in [0, n), in unspecified order and threads, and returns when
  // all calls have finished. If a call throws, no new indices are started, the running ones finish,
  // and the first exception is rethrown here. Concurrent calls from different threads are
  // serialized; a nested call from inside body runs inline on the calling thread instead of
  // deadlocking.
  void parallel_for(std::size_t n, const std::function<void(std::size_t)>& body);

 private:
  void worker_loop();
  void run_tasks();

  std::vector<std::thread> workers_;
  std::mutex call_mutex_;  // serializes parallel_for callers

  // Job state: written under mutex_ before a job opens, read by workers after they take mutex_.
  std::mutex mutex_;
  std::condition_variable start_cv_;
  std::condition_variable done_cv_;
  std::uint64_t epoch_ = 0;  // bumped once per job so sleeping workers notice new work
  bool open_ = false;        // workers may join the current job only while it is open
  bool stop_ = false;
  std::size_t busy_ = 0;  // workers currently inside run_tasks for the open job
  const std::function<void(std::size_t)>* body_ = nullptr;
  std::size_t n_ = 0;
  std::atomic<std::size_t> next_{0};
  std::atomic<bool> failed_{false};
  std::exception_ptr error_;  // first exception, guarded by mutex_
};

}  // namespace dlc::optim
