// TaskPool: a fixed set of worker threads draining a bounded FIFO of tasks.
//
// Submit() blocks while the queue holds `max_queued` tasks, so a fast producer
// (the GL render loop) cannot run ahead of slow consumers (PNG encoding) by more
// than a bounded amount of memory. The first error Status returned by a task is
// kept; Finish() waits for all tasks and returns it.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "core/util/status.h"

namespace sfsat {

class TaskPool {
 public:
  // num_threads <= 0 means std::thread::hardware_concurrency().
  TaskPool(int num_threads, int max_queued);
  ~TaskPool();
  TaskPool(const TaskPool&) = delete;
  TaskPool& operator=(const TaskPool&) = delete;

  void Submit(std::function<Status()> task);
  // Waits until every submitted task has run; returns the first error.
  Status Finish();
  int num_threads() const { return static_cast<int>(workers_.size()); }

 private:
  void WorkerLoop();

  std::mutex mutex_;
  std::condition_variable has_work_;
  std::condition_variable has_room_;
  std::condition_variable idle_;
  std::deque<std::function<Status()>> queue_;
  std::vector<std::thread> workers_;
  int max_queued_;
  int running_ = 0;
  bool stopping_ = false;
  Status first_error_;
};

}  // namespace sfsat
