#include "core/util/task_pool.h"

#include <algorithm>

namespace sfsat {

TaskPool::TaskPool(int num_threads, int max_queued) : max_queued_(std::max(1, max_queued)) {
  if (num_threads <= 0) num_threads = std::max(1u, std::thread::hardware_concurrency());
  workers_.reserve(num_threads);
  for (int i = 0; i < num_threads; ++i) workers_.emplace_back([this] { WorkerLoop(); });
}

TaskPool::~TaskPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  has_work_.notify_all();
  for (auto& w : workers_) w.join();
}

void TaskPool::Submit(std::function<Status()> task) {
  std::unique_lock<std::mutex> lock(mutex_);
  has_room_.wait(lock, [this] { return static_cast<int>(queue_.size()) < max_queued_; });
  queue_.push_back(std::move(task));
  has_work_.notify_one();
}

Status TaskPool::Finish() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_.wait(lock, [this] { return queue_.empty() && running_ == 0; });
  return first_error_;
}

void TaskPool::WorkerLoop() {
  for (;;) {
    std::function<Status()> task;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      has_work_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping and drained
      task = std::move(queue_.front());
      queue_.pop_front();
      ++running_;
    }
    has_room_.notify_one();
    Status status = task();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!status.ok() && first_error_.ok()) first_error_ = status;
      --running_;
      if (queue_.empty() && running_ == 0) idle_.notify_all();
    }
  }
}

}  // namespace sfsat
