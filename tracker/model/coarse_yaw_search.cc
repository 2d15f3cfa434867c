#include "tracker/model/coarse_yaw_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/geometry/rotation.h"

namespace sfsat {

Status CoarseYawSearchOptions::Check() const {
  if (num_yaw_steps < 1) return Status::Error("num_yaw_steps: expected >= 1");
  if (max_lm_iterations < 1) return Status::Error("max_lm_iterations: expected >= 1");
  if (!(distinct_yaw_deg > 0.0 && distinct_yaw_deg < 180.0)) {
    return Status::Error("distinct_yaw_deg: expected a number in (0, 180)");
  }
  return Status::Ok();
}

double YawDeg(const Eigen::Quaterniond& rotation) {
  const Eigen::Vector3d x = rotation * Eigen::Vector3d::UnitX();
  return RadToDeg(std::atan2(x.y(), x.x()));
}

StatusOr<CoarseYawSearchResult> SearchYaw(const RigidFrame& reference, const RigidFrame& frame,
                                          const RigidAlignmentOptions& alignment,
                                          const CoarseYawSearchOptions& options) {
  SFSAT_RETURN_IF_ERROR(options.Check().WithContext("coarse yaw search options"));
  const auto start = std::chrono::steady_clock::now();
  RigidAlignmentOptions short_run = alignment;
  short_run.max_outer_iterations = 1;
  short_run.max_lm_iterations = options.max_lm_iterations;
  const Eigen::Vector3d& from = reference.hull_centroid_m;
  const Eigen::Vector3d& to = frame.hull_centroid_m;
  CoarseYawSearchResult result;
  std::vector<Rigid3d> refined;
  for (int i = 0; i < options.num_yaw_steps; ++i) {
    CoarseYawCandidate candidate;
    candidate.start_yaw_deg = 360.0 * i / options.num_yaw_steps;
    const Eigen::Quaterniond yaw(
        Eigen::AngleAxisd(DegToRad(candidate.start_yaw_deg), Eigen::Vector3d::UnitZ()));
    // x -> yaw (x - from) + to.
    Rigid3d motion(yaw, to - yaw * from);
    StatusOr<ReferenceAlignmentSummary> summary =
        AlignToReferenceFrame(reference, frame, short_run, &motion);
    if (!summary.ok()) {
      return summary.status().WithContext("coarse yaw search, candidate " +
                                          std::to_string(candidate.start_yaw_deg) + " deg");
    }
    candidate.refined_yaw_deg = YawDeg(motion.rotation);
    candidate.cost_per_term = summary->cost_per_term;
    result.candidates.push_back(candidate);
    refined.push_back(motion);
  }
  const auto yaw_distance = [](double a, double b) {
    const double d = std::abs(a - b);
    return std::min(d, 360.0 - d);
  };
  // The best short runs with distinct refined yaws, aligned in full.
  std::vector<int> order(result.candidates.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return result.candidates[a].cost_per_term < result.candidates[b].cost_per_term;
  });
  std::vector<int> chosen;
  for (int i : order) {
    if (static_cast<int>(chosen.size()) == options.num_full_alignments) break;
    bool distinct = true;
    for (int c : chosen) {
      distinct = distinct && yaw_distance(result.candidates[i].refined_yaw_deg,
                                          result.candidates[c].refined_yaw_deg) >
                                 0.5 * options.distinct_yaw_deg;
    }
    if (distinct) chosen.push_back(i);
  }
  for (int i : chosen) {
    CoarseYawCandidate& candidate = result.candidates[i];
    SFSAT_ASSIGN_OR_RETURN(const ReferenceAlignmentSummary summary,
                           AlignToReferenceFrame(reference, frame, alignment, &refined[i]));
    candidate.fully_aligned = true;
    candidate.final_yaw_deg = YawDeg(refined[i].rotation);
    candidate.final_cost_per_term = summary.cost_per_term;
    if (result.best < 0 ||
        candidate.final_cost_per_term < result.candidates[result.best].final_cost_per_term) {
      result.best = i;
    }
  }
  result.frame_from_reference = refined[result.best];
  const CoarseYawCandidate& best = result.candidates[result.best];
  double second = std::numeric_limits<double>::infinity();
  for (const CoarseYawCandidate& c : result.candidates) {
    if (yaw_distance(c.fully_aligned ? c.final_yaw_deg : c.refined_yaw_deg, best.final_yaw_deg) <=
        options.distinct_yaw_deg) {
      continue;
    }
    second = std::min(second, c.fully_aligned ? c.final_cost_per_term : c.cost_per_term);
  }
  result.ambiguity_ratio = best.final_cost_per_term > 0 ? second / best.final_cost_per_term
                                                        : std::numeric_limits<double>::infinity();
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace sfsat
