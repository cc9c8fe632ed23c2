#include "dlc_server/solver_pool.hpp"

namespace dlc::server {

SolverPool::SolverPool(std::size_t threads, std::size_t queue_capacity)
    : capacity_(queue_capacity) {
  for (std::size_t i = 0; i < threads; ++i) workers_.emplace_back([this] { loop(); });
}

SolverPool::~SolverPool() {
  stop();
}

bool SolverPool::try_submit(Job job) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_ || queue_.size() >= capacity_) return false;
    queue_.push_back(std::move(job));
  }
  cv_.notify_one();
  return true;
}

std::size_t SolverPool::queue_depth() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return queue_.size();
}

std::size_t SolverPool::stop() {
  std::size_t dropped = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_ && workers_.empty()) return 0;
    stopping_ = true;
    dropped = queue_.size();
    queue_.clear();
  }
  cv_.notify_all();
  for (auto& w : workers_)
    if (w.joinable()) w.join();
  workers_.clear();
  return dropped;
}

void SolverPool::loop() {
  for (;;) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      job = std::move(queue_.front());
      queue_.pop_front();
    }
    job();
  }
}

}  // namespace dlc::server
