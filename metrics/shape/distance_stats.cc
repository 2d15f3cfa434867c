#include "metrics/shape/distance_stats.h"

#include <algorithm>
#include <utility>

namespace sfsat {
namespace {

// Nearest-rank quantile of (value, weight) pairs sorted by value, total weight 1.
double WeightedQuantile(const std::vector<std::pair<double, double>>& sorted, double q) {
  double cumulative = 0.0;
  for (const auto& [value, weight] : sorted) {
    cumulative += weight;
    // Tolerance: with n equal weights the sum reaches k/n only up to rounding.
    if (cumulative >= q * (1.0 - 1e-12)) return value;
  }
  return sorted.back().first;
}

DistanceStats StatsOfWeighted(std::vector<std::pair<double, double>> items) {
  DistanceStats stats;
  if (items.empty()) return stats;
  std::sort(items.begin(), items.end());
  double mean = 0.0;
  for (const auto& [value, weight] : items) mean += value * weight;
  stats.count = static_cast<int64_t>(items.size());
  stats.mean_mm = 1000.0 * mean;
  stats.median_mm = 1000.0 * WeightedQuantile(items, 0.5);
  stats.p95_mm = 1000.0 * WeightedQuantile(items, 0.95);
  stats.max_mm = 1000.0 * items.back().first;
  return stats;
}

}  // namespace

DistanceStats ComputeDistanceStats(const std::vector<double>& distances_m) {
  std::vector<std::pair<double, double>> items;
  items.reserve(distances_m.size());
  const double weight = 1.0 / std::max<size_t>(distances_m.size(), 1);
  for (double d : distances_m) items.emplace_back(d, weight);
  return StatsOfWeighted(std::move(items));
}

DistanceStats ComputeMixtureDistanceStats(const std::vector<double>& a_m,
                                          const std::vector<double>& b_m) {
  if (a_m.empty()) return ComputeDistanceStats(b_m);
  if (b_m.empty()) return ComputeDistanceStats(a_m);
  std::vector<std::pair<double, double>> items;
  items.reserve(a_m.size() + b_m.size());
  for (double d : a_m) items.emplace_back(d, 0.5 / a_m.size());
  for (double d : b_m) items.emplace_back(d, 0.5 / b_m.size());
  return StatsOfWeighted(std::move(items));
}

}  // namespace sfsat
