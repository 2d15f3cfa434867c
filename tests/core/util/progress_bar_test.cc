#include "core/util/progress_bar.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <thread>
#include <vector>

namespace sfsat {
namespace {

std::string ReadAll(std::FILE* f) {
  std::rewind(f);
  std::string out;
  char buffer[256];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof(buffer), f)) > 0) out.append(buffer, n);
  return out;
}

TEST(ProgressBarTest, PrintsRateLimitedLinesAndTheFinalOne) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    ProgressBar bar("render", 480, "frames", true, /*min_interval_s=*/3600.0, f);
    for (int i = 0; i < 37; ++i) bar.Increment();
    EXPECT_EQ(bar.done(), 37);
    EXPECT_EQ(bar.Line().substr(0, 23), "render: 37/480 frames (");
    EXPECT_NE(bar.Line().find("fps, eta"), std::string::npos) << bar.Line();
    bar.Set(480);
    bar.Finish();
    bar.Finish();  // idempotent
  }
  const std::string out = ReadAll(f);
  std::fclose(f);
  // Rate limit of an hour: only the final line is printed (a file is not a tty).
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  EXPECT_EQ(out.rfind("render: 480/480 frames (", 0), 0u) << out;
}

TEST(ProgressBarTest, DisabledIsSilentAndThreadsAreCounted) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    ProgressBar bar("track", 4000, "frames", /*enabled=*/false, 0.0, f);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) {
      threads.emplace_back([&] {
        for (int i = 0; i < 1000; ++i) bar.Increment();
      });
    }
    for (auto& t : threads) t.join();
    EXPECT_EQ(bar.done(), 4000);
  }
  EXPECT_TRUE(ReadAll(f).empty());
  std::fclose(f);
}

}  // namespace
}  // namespace sfsat
