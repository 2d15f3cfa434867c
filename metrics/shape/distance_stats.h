// DistanceStats: the summary of a set of distances that every shape metric
// reports (count, mean, median, 95th percentile, max; millimetres).
//
// Percentiles are nearest-rank: the q-quantile is the smallest value whose
// cumulative weight reaches q (for n equal weights, the value at sorted index
// ceil(q n) - 1), so they are always one of the measured distances.
#pragma once

#include <cstdint>
#include <vector>

namespace sfsat {

struct DistanceStats {
  int64_t count = 0;
  double mean_mm = 0.0;
  double median_mm = 0.0;
  double p95_mm = 0.0;
  double max_mm = 0.0;
};

// Of distances in metres; all zero for an empty set.
DistanceStats ComputeDistanceStats(const std::vector<double>& distances_m);
// Of the equal-weight mixture of two sets (each set weighs 1/2 in total, so
// the larger set does not dominate): mean = (mean_a + mean_b) / 2, and the
// median and p95 are those of the mixture. count = |a| + |b|. If one set is
// empty, the stats of the other.
DistanceStats ComputeMixtureDistanceStats(const std::vector<double>& a_m,
                                          const std::vector<double>& b_m);

}  // namespace sfsat
