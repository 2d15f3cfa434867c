// Progress of long work on stderr, e.g. "render: 37/480 frames (12.3 fps, eta 30 s)".
//
// Prints at most every min_interval_s (and always the final line), so it costs
// nothing measurable inside loops. Thread-safe: workers may call Increment()
// concurrently. Silent when disabled (tests, --quiet).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

namespace sfsat {

class ProgressBar {
 public:
  ProgressBar(std::string label, int total, std::string unit = "frames", bool enabled = true,
              double min_interval_s = 0.25, std::FILE* stream = stderr);
  ~ProgressBar();  // prints the final line if Finish() was not called
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void Increment(int amount = 1);
  void Set(int done);
  void Finish();  // prints the final line with the total time
  int done() const { return done_.load(); }
  // The line that would be printed now (without a newline), for tests and logs.
  std::string Line() const;

 private:
  void MaybePrint(bool force);

  std::string label_;
  int total_;
  std::string unit_;
  bool enabled_;
  double min_interval_s_;
  std::FILE* stream_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
  std::atomic<int> done_{0};
  bool finished_ = false;
  bool printed_any_ = false;
  mutable std::mutex mutex_;
};

}  // namespace sfsat
