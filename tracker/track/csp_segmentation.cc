#include "tracker/track/csp_segmentation.h"

#include <cmath>
#include <limits>
#include <unordered_map>

namespace sfsat {
namespace {

struct CellKey {
  int x, y, z;
  bool operator==(const CellKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct CellHash {
  size_t operator()(const CellKey& k) const {
    return (static_cast<size_t>(k.x) * 73856093u) ^ (static_cast<size_t>(k.y) * 19349663u) ^
           (static_cast<size_t>(k.z) * 83492791u);
  }
};

CellKey KeyOf(const Eigen::Vector3d& p, double cell) {
  return {static_cast<int>(std::floor(p.x() / cell)), static_cast<int>(std::floor(p.y() / cell)),
          static_cast<int>(std::floor(p.z() / cell))};
}

}  // namespace

Status CspSegmentationOptions::Check() const {
  if (!(max_distance_m > 0.0) || !std::isfinite(max_distance_m)) {
    return Status::Error("max_distance_m: expected a positive number of metres");
  }
  if (!(ambiguity_ratio >= 1.0) || !std::isfinite(ambiguity_ratio)) {
    return Status::Error("ambiguity_ratio: expected a number >= 1");
  }
  return Status::Ok();
}

std::vector<int> SegmentCspsByNearestModelPoint(const std::vector<Eigen::Vector3d>& points_in_world,
                                                const std::vector<int>& part_ids,
                                                const std::vector<Eigen::Vector3d>& csps_in_world,
                                                const CspSegmentationOptions& options) {
  // Cells this large make the 27-cell neighbourhood cover every point that can
  // decide the CSP: the nearest one (<= max_distance_m) and, for the ambiguity
  // test, any other part within ambiguity_ratio times that distance.
  const double cell = options.max_distance_m * options.ambiguity_ratio;
  std::unordered_map<CellKey, std::vector<int>, CellHash> grid;
  for (size_t i = 0; i < points_in_world.size(); ++i) {
    grid[KeyOf(points_in_world[i], cell)].push_back(static_cast<int>(i));
  }
  std::vector<int> result(csps_in_world.size(), 0);
  for (size_t c = 0; c < csps_in_world.size(); ++c) {
    const Eigen::Vector3d& q = csps_in_world[c];
    const CellKey key = KeyOf(q, cell);
    double best = std::numeric_limits<double>::infinity();
    int best_part = 0;
    // Nearest squared distance per part, only for the few parts nearby.
    std::vector<std::pair<int, double>> per_part;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find({key.x + dx, key.y + dy, key.z + dz});
          if (it == grid.end()) continue;
          for (int i : it->second) {
            const double d2 = (points_in_world[i] - q).squaredNorm();
            const int part = part_ids[i];
            bool found = false;
            for (auto& entry : per_part) {
              if (entry.first == part) {
                entry.second = std::min(entry.second, d2);
                found = true;
              }
            }
            if (!found) per_part.push_back({part, d2});
            if (d2 < best) {
              best = d2;
              best_part = part;
            }
          }
        }
      }
    }
    if (best_part == 0 || best > options.max_distance_m * options.max_distance_m) continue;
    const double limit = options.ambiguity_ratio * options.ambiguity_ratio * best;
    bool ambiguous = false;
    for (const auto& entry : per_part) {
      if (entry.first != best_part && entry.second < limit) ambiguous = true;
    }
    if (!ambiguous) result[c] = best_part;
  }
  return result;
}

}  // namespace sfsat
