#include "tracker/sfs/distance_transform.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace sfsat {
namespace {

// Column distances at or above this are "no foreground in the column".
constexpr int32_t kNoForeground = std::numeric_limits<int32_t>::max() / 4;

// The intersection of the parabolas (x - p)^2 + fp and (x - q)^2 + fq of sites
// p < q, as the fraction num / den (den > 0): with F(x) = f(x) + x^2 it is at
// (F(q) - F(p)) / (2 (q - p)).
struct Intersection {
  int64_t num, den;
};
Intersection IntersectionOf(int64_t p, int64_t fp, int64_t q, int64_t fq) {
  return {(fq + q * q) - (fp + p * p), 2 * (q - p)};
}

// Whether the parabolas of sites a < b < c leave b out of the lower envelope:
// b's intersection with c lies at or left of its intersection with a, the
// fractions compared exactly by cross-multiplying.
bool Hidden(int64_t a, int64_t fa, int64_t b, int64_t fb, int64_t c, int64_t fc) {
  const Intersection ab = IntersectionOf(a, fa, b, fb);
  const Intersection bc = IntersectionOf(b, fb, c, fc);
  return bc.num * ab.den <= ab.num * bc.den;
}

// Pass 1's sweep down: the distance to the nearest foreground pixel at or
// above, from the row above's (null for the first row).
void DownwardRow(const uint8_t* __restrict mask, const int32_t* __restrict above, int width,
                 int32_t* __restrict g) {
  if (above == nullptr) {
    for (int x = 0; x < width; ++x) g[x] = mask[x] != 0 ? 0 : kNoForeground;
    return;
  }
  for (int x = 0; x < width; ++x) {
    const int32_t from_above = std::min(above[x] + 1, kNoForeground);
    g[x] = mask[x] != 0 ? 0 : from_above;
  }
}

// Pass 1's sweep up: the nearer of that and the row below's plus one.
void UpwardRow(const int32_t* __restrict below, int width, int32_t* __restrict g) {
  for (int x = 0; x < width; ++x) g[x] = std::min(g[x], below[x] + 1);
}

// ceil(num / den) for den > 0.
int64_t CeilDiv(int64_t num, int64_t den) {
  return num >= 0 ? (num + den - 1) / den : -((-num) / den);
}

// out[i] = sqrtf(squared[i]): IEEE square roots, correctly rounded either way,
// four at a time where SSE2 is there (the scalar loop was a third of the time).
void SquareRoots(const int32_t* squared, int n, float* out) {
  int i = 0;
#ifdef __SSE2__
  for (; i + 4 <= n; i += 4) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(squared + i));
    _mm_storeu_ps(out + i, _mm_sqrt_ps(_mm_cvtepi32_ps(v)));
  }
#endif
  for (; i < n; ++i) out[i] = std::sqrt(static_cast<float>(squared[i]));
}

}  // namespace

void DistanceToForeground(const cv::Mat& mask, cv::Mat* distance_px) {
  CV_Assert(mask.type() == CV_8UC1 && mask.cols < 32768 && mask.rows < 32768);
  const int width = mask.cols, height = mask.rows;
  distance_px->create(height, width, CV_32FC1);

  // Pass 1, per column: the vertical distance (rows) to the nearest foreground
  // pixel, kNoForeground for none; row by row, so that the loops run along
  // memory and vectorise. The buffers are kept per thread, not reallocated per
  // image.
  thread_local std::vector<int32_t> vertical;
  thread_local std::vector<int32_t> squared;  // < 2^31 for the sizes allowed
  vertical.resize(static_cast<size_t>(width) * height);
  squared.resize(width);
  for (int y = 0; y < height; ++y) {
    int32_t* g = &vertical[static_cast<size_t>(y) * width];
    DownwardRow(mask.ptr<uint8_t>(y), y > 0 ? g - width : nullptr, width, g);
  }
  for (int y = height - 2; y >= 0; --y) {
    int32_t* g = &vertical[static_cast<size_t>(y) * width];
    UpwardRow(g + width, width, g);
  }
  // The parabola sites: the columns holding foreground, whose top row's
  // distance is then finite.
  std::vector<int> columns;
  for (int x = 0; x < width; ++x) {
    if (vertical[x] < kNoForeground) columns.push_back(x);
  }
  if (columns.empty()) {
    distance_px->setTo(std::numeric_limits<float>::infinity());
    return;
  }

  // Pass 2, per row: d^2(x) = min over sites q of (x - q)^2 + f(q) with
  // f(q) = vertical(q)^2, from the lower envelope of the sites' parabolas.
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
    // Site k is lowest from the first pixel at or right of its intersection with
    // site k - 1 up to that of site k + 1 (the intersections increase along the
    // envelope): fill each site's pixels in one tight loop.
    int begin = 0;
    for (size_t k = 0; k < n; ++k) {
      int end = width;
      if (k + 1 < n) {
        const Intersection next = IntersectionOf(site[k], site_f[k], site[k + 1], site_f[k + 1]);
        end = static_cast<int>(std::clamp<int64_t>(CeilDiv(next.num, next.den), begin, width));
      }
      const int32_t q = static_cast<int32_t>(site[k]);
      const int32_t fq = static_cast<int32_t>(site_f[k]);
      for (int x = begin; x < end; ++x) squared[x] = (x - q) * (x - q) + fq;
      begin = end;
    }
    SquareRoots(squared.data(), width, distance_px->ptr<float>(y));
  }
}

}  // namespace sfsat
