#include "metrics/track/lost_intervals.h"

#include <gtest/gtest.h>

namespace sfsat {
namespace {

std::vector<int> Range(int n) {
  std::vector<int> frames;
  for (int i = 0; i < n; ++i) frames.push_back(i);
  return frames;
}

TEST(LostIntervalsTest, TwoFramesOverIsAGlitchThreeIsLost) {
  // frames:               0  1  2  3  4  5  6  7  8  9
  const std::vector<bool> over = {0, 1, 1, 0, 1, 1, 1, 0, 0, 0};
  const std::vector<LostInterval> lost = FindLostIntervals(Range(10), over, 3);
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].first_frame, 4);
  EXPECT_EQ(lost[0].last_frame, 6);
  EXPECT_EQ(lost[0].num_frames, 3);
  ASSERT_TRUE(lost[0].recovery_frame.has_value());
  EXPECT_EQ(*lost[0].recovery_frame, 7);
  EXPECT_EQ(*lost[0].recovery_frames, 3);
}

TEST(LostIntervalsTest, NeverRecoveredAndSeveralIntervals) {
  const std::vector<bool> over = {1, 1, 1, 1, 0, 1, 0, 1, 1, 1};
  const std::vector<LostInterval> lost = FindLostIntervals(Range(10), over, 3);
  ASSERT_EQ(lost.size(), 2u);
  EXPECT_EQ(lost[0].first_frame, 0);
  EXPECT_EQ(lost[0].last_frame, 3);
  EXPECT_EQ(*lost[0].recovery_frame, 4);
  EXPECT_EQ(lost[1].first_frame, 7);
  EXPECT_EQ(lost[1].last_frame, 9);
  EXPECT_FALSE(lost[1].recovery_frame.has_value());
  EXPECT_FALSE(lost[1].recovery_frames.has_value());
}

TEST(LostIntervalsTest, FrameNumbersNeedNotBeConsecutive) {
  // Every second frame tracked: three consecutive tracked frames 10, 12, 14.
  const std::vector<int> frames = {8, 10, 12, 14, 16};
  const std::vector<bool> over = {0, 1, 1, 1, 0};
  const std::vector<LostInterval> lost = FindLostIntervals(frames, over, 3);
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].first_frame, 10);
  EXPECT_EQ(lost[0].last_frame, 14);
  EXPECT_EQ(*lost[0].recovery_frame, 16);
  EXPECT_TRUE(FindLostIntervals(frames, over, 4).empty());
  EXPECT_EQ(FindLostIntervals(frames, over, 1).size(), 1u);
  EXPECT_TRUE(FindLostIntervals({}, {}, 3).empty());
}

}  // namespace
}  // namespace sfsat
