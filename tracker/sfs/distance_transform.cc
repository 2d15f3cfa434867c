#include "tracker/sfs/distance_transform.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace sfsat {
namespace {

// Column distances at or above this are "no foreground in the column".
constexpr int32_t kNoForeground = std::numeric_limits<int32_t>::max() / 4;

// Whether the parabolas of sites a < b < c leave b out of the lower envelope:
// b's intersection with c lies at or left of its intersection with a. With
// F(x) = f(x) + x^2 the intersection of sites p < q is at
// s(p, q) = (F(q) - F(p)) / (2 (q - p)); the fractions are compared exactly by
// cross-multiplying (both denominators positive).
bool Hidden(int64_t a, int64_t fa, int64_t b, int64_t fb, int64_t c, int64_t fc) {
  const int64_t num_ab = (fb + b * b) - (fa + a * a), den_ab = 2 * (b - a);
  const int64_t num_bc = (fc + c * c) - (fb + b * b), den_bc = 2 * (c - b);
  return num_bc * den_ab <= num_ab * den_bc;
}

}  // namespace

void DistanceToForeground(const cv::Mat& mask, cv::Mat* distance_px) {
  CV_Assert(mask.type() == CV_8UC1);
  const int width = mask.cols, height = mask.rows;
  distance_px->create(height, width, CV_32FC1);

  // Pass 1, per column: the vertical distance (rows) to the nearest foreground
  // pixel, as squared distances f; row by row so that the loops run along
  // memory and vectorise.
  std::vector<int32_t> vertical(static_cast<size_t>(width) * height);
  std::vector<uint8_t> column_has_foreground(width, 0);
  for (int y = 0; y < height; ++y) {
    const uint8_t* m = mask.ptr<uint8_t>(y);
    int32_t* g = &vertical[static_cast<size_t>(y) * width];
    const int32_t* above = y > 0 ? g - width : nullptr;
    for (int x = 0; x < width; ++x) {
      const int32_t from_above = above != nullptr ? above[x] + 1 : kNoForeground;
      g[x] = m[x] != 0 ? 0 : std::min(from_above, kNoForeground);
      column_has_foreground[x] |= m[x] != 0;
    }
  }
  for (int y = height - 2; y >= 0; --y) {
    int32_t* g = &vertical[static_cast<size_t>(y) * width];
    const int32_t* below = g + width;
    for (int x = 0; x < width; ++x) g[x] = std::min(g[x], below[x] + 1);
  }
  std::vector<int> columns;  // the parabola sites: columns holding foreground
  for (int x = 0; x < width; ++x) {
    if (column_has_foreground[x]) columns.push_back(x);
  }
  if (columns.empty()) {
    distance_px->setTo(std::numeric_limits<float>::infinity());
    return;
  }

  // Pass 2, per row: d^2(x) = min over sites q of (x - q)^2 + f(q), from the
  // lower envelope of the sites' parabolas.
  std::vector<int64_t> site(columns.size()), site_f(columns.size());
  for (int y = 0; y < height; ++y) {
    const int32_t* g = &vertical[static_cast<size_t>(y) * width];
    size_t n = 0;  // sites on the envelope, left to right
    for (int q : columns) {
      const int64_t fq = int64_t{g[q]} * g[q];
      while (n >= 2 && Hidden(site[n - 2], site_f[n - 2], site[n - 1], site_f[n - 1], q, fq)) --n;
      site[n] = q;
      site_f[n] = fq;
      ++n;
    }
    float* out = distance_px->ptr<float>(y);
    size_t k = 0;
    for (int x = 0; x < width; ++x) {
      // Each envelope site is lowest on one interval, in order: move on while
      // the next one is at least as low at x.
      const auto value = [&](size_t i) {
        const int64_t dx = x - site[i];
        return dx * dx + site_f[i];
      };
      int64_t best = value(k);
      while (k + 1 < n) {
        const int64_t next = value(k + 1);
        if (next > best) break;
        best = next;
        ++k;
      }
      out[x] = std::sqrt(static_cast<float>(best));
    }
  }
}

}  // namespace sfsat
