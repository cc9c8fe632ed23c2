#include <algorithm>

#include "dlc/optim/thread_pool.hpp"

namespace dlc::optim {

namespace {
// The pool whose job the current thread is executing; used to run nested calls inline.
thread_local const ThreadPool* tls_active_pool = nullptr;
}  // namespace

ThreadPool::ThreadPool(std::size_t threads) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  workers_.reserve(threads - 1);
  for (std::size_t i = 1; i < threads; ++i) workers_.emplace_back([this] { worker_loop(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_cv_.notify_all();
  for (auto& w : workers_) w.join();
}

void ThreadPool::parallel_for(std::size_t n, const std::function<void(std::size_t)>& body) {
  if (n == 0) return;
  // Inline when there is nothing to share: no wake-up cost, exceptions propagate directly.
  if (workers_.empty() || n == 1 || tls_active_pool == this) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
  std::lock_guard<std::mutex> call_lock(call_mutex_);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    body_ = &body;
    n_ = n;
    next_.store(0, std::memory_order_relaxed);
    failed_.store(false, std::memory_order_relaxed);
    error_ = nullptr;
    open_ = true;
    ++epoch_;
  }
  start_cv_.notify_all();

  tls_active_pool = this;
  run_tasks();
  tls_active_pool = nullptr;

  std::exception_ptr error;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    // Every index is claimed once run_tasks returns; wait for workers still running theirs. Workers
    // that have not woken yet will find the job closed and never touch body.
    done_cv_.wait(lock, [this] { return busy_ == 0; });
    open_ = false;
    body_ = nullptr;
    error = std::move(error_);
    error_ = nullptr;
  }
  if (error) std::rethrow_exception(error);
}

void ThreadPool::run_tasks() {
  const auto& body = *body_;
  const std::size_t n = n_;
  while (!failed_.load(std::memory_order_relaxed)) {
    const std::size_t i = next_.fetch_add(1, std::memory_order_relaxed);
    if (i >= n) break;
    try {
      body(i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_ = std::current_exception();
      failed_.store(true, std::memory_order_relaxed);
    }
  }
}

void ThreadPool::worker_loop() {
  tls_active_pool = this;
  std::uint64_t seen_epoch = 0;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    start_cv_.wait(lock, [&] { return stop_ || epoch_ != seen_epoch; });
    if (stop_) return;
    seen_epoch = epoch_;
    if (!open_) continue;  // woke after the caller already finished this job alone
    ++busy_;
    lock.unlock();
    run_tasks();
    lock.lock();
    if (--busy_ == 0) done_cv_.notify_one();
  }
}

}  // namespace dlc::optim
