#include "core/util/progress_bar.h"

#include <unistd.h>

#include <cmath>

namespace sfsat {

ProgressBar::ProgressBar(std::string label, int total, std::string unit, bool enabled,
                         double min_interval_s, std::FILE* stream)
    : label_(std::move(label)),
      total_(total),
      unit_(std::move(unit)),
      enabled_(enabled),
      min_interval_s_(min_interval_s),
      stream_(stream),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

ProgressBar::~ProgressBar() { Finish(); }

void ProgressBar::Increment(int amount) {
  done_.fetch_add(amount);
  MaybePrint(false);
}

void ProgressBar::Set(int done) {
  done_.store(done);
  // The completed state is printed once, by Finish(), with the total time.
  if (done < total_) MaybePrint(false);
}

void ProgressBar::Finish() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (finished_) return;
  }
  MaybePrint(true);
  std::lock_guard<std::mutex> lock(mutex_);
  finished_ = true;
}

std::string ProgressBar::Line() const {
  const int done = done_.load();
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed_s > 0 ? done / elapsed_s : 0.0;
  char buffer[256];
  if (total_ > 0 && done < total_ && rate > 0) {
    const double eta_s = (total_ - done) / rate;
    std::snprintf(buffer, sizeof(buffer), "%s: %d/%d %s (%.1f %s/s, eta %.0f s)", label_.c_str(),
                  done, total_, unit_.c_str(), rate, unit_ == "frames" ? "f" : unit_.c_str(),
                  eta_s);
    // "frames/s" reads as fps.
    if (unit_ == "frames") {
      std::snprintf(buffer, sizeof(buffer), "%s: %d/%d %s (%.1f fps, eta %.0f s)", label_.c_str(),
                    done, total_, unit_.c_str(), rate, eta_s);
    }
  } else if (total_ > 0) {
    std::snprintf(buffer, sizeof(buffer), "%s: %d/%d %s (%.1f s)", label_.c_str(), done, total_,
                  unit_.c_str(), elapsed_s);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%s: %d %s (%.1f s)", label_.c_str(), done, unit_.c_str(),
                  elapsed_s);
  }
  return buffer;
}

void ProgressBar::MaybePrint(bool force) {
  if (!enabled_ || stream_ == nullptr) return;
  std::unique_lock<std::mutex> lock(mutex_, std::defer_lock);
  if (force) {
    lock.lock();
  } else if (!lock.try_lock()) {
    return;  // another thread is printing; skip rather than wait
  }
  if (finished_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && std::chrono::duration<double>(now - last_print_).count() < min_interval_s_) return;
  last_print_ = now;
  // On a terminal, redraw one line; in a log file, one line per update.
  const bool tty = isatty(fileno(stream_)) != 0;
  const std::string line = Line();
  if (tty) {
    std::fprintf(stream_, "\r%s\033[K%s", line.c_str(), force ? "\n" : "");
  } else {
    std::fprintf(stream_, "%s\n", line.c_str());
  }
  std::fflush(stream_);
  printed_any_ = true;
}

}  // namespace sfsat
