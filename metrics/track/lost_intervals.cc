#include "metrics/track/lost_intervals.h"

#include <cassert>

namespace sfsat {

std::vector<LostInterval> FindLostIntervals(const std::vector<int>& frames,
                                            const std::vector<bool>& over, int min_frames) {
  assert(frames.size() == over.size() && "FindLostIntervals: one flag per frame");
  assert(min_frames >= 1);
  std::vector<LostInterval> intervals;
  const int n = static_cast<int>(frames.size());
  int i = 0;
  while (i < n) {
    if (!over[i]) {
      ++i;
      continue;
    }
    int end = i;  // one past the run
    while (end < n && over[end]) ++end;
    if (end - i >= min_frames) {
      LostInterval interval;
      interval.first_frame = frames[i];
      interval.last_frame = frames[end - 1];
      interval.num_frames = end - i;
      if (end < n) {
        interval.recovery_frame = frames[end];
        interval.recovery_frames = end - i;
      }
      intervals.push_back(interval);
    }
    i = end;
  }
  return intervals;
}

}  // namespace sfsat
