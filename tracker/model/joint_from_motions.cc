#include "tracker/model/joint_from_motions.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/geometry/rotation.h"

namespace sfsat {

const char* JointKindName(JointKind kind) { return kind == JointKind::kBall ? "ball" : "hinge"; }

Status JointSolveOptions::Check() const {
  if (!(min_range_deg >= 0.0 && min_range_deg < 180.0)) {
    return Status::Error("min_range_deg: expected a number in [0, 180)");
  }
  if (!(min_singular_ratio > 0.0 && min_singular_ratio < 1.0)) {
    return Status::Error("min_singular_ratio: expected a number in (0, 1)");
  }
  if (!(outlier_factor > 1.0)) return Status::Error("outlier_factor: expected > 1");
  if (!(outlier_floor_mm >= 0.0)) return Status::Error("outlier_floor_mm: expected >= 0");
  return Status::Ok();
}

namespace {

// One least-squares solve over the frames with keep[j]; fills everything but
// the dropped list.
StatusOr<JointEstimate> SolveOnce(JointKind kind, const std::vector<Rigid3d>& relative,
                                  const std::vector<bool>& keep, const HingeLocator& hinge,
                                  const JointSolveOptions& options) {
  JointEstimate estimate;
  estimate.kind = kind;
  JointConditioning& c = estimate.conditioning;
  c.num_frames = static_cast<int>(relative.size());
  // Normal equations of the stacked (R_j - I) X = -t_j.
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  Eigen::Vector3d largest_axis = Eigen::Vector3d::UnitX();
  for (size_t j = 0; j < relative.size(); ++j) {
    if (!keep[j]) continue;
    const Rigid3d& n = relative[j];
    const Eigen::Matrix3d a = n.rotation.toRotationMatrix() - Eigen::Matrix3d::Identity();
    ata += a.transpose() * a;
    atb += a.transpose() * (-n.translation);
    const Eigen::AngleAxisd turn(n.rotation.normalized());
    const double angle_deg = RadToDeg(std::abs(turn.angle()));
    if (angle_deg > c.range_deg) {
      c.range_deg = angle_deg;
      largest_axis = turn.angle() >= 0 ? turn.axis() : Eigen::Vector3d(-turn.axis());
    }
  }
  if (c.range_deg < options.min_range_deg) {
    std::ostringstream message;
    message.precision(3);
    message << "the moving part turns at most " << c.range_deg << " deg relative to the base, "
            << options.min_range_deg
            << " deg needed to locate the joint (does the exercise move the joint?)";
    return Status::Error(message.str());
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(ata, Eigen::ComputeFullU | Eigen::ComputeFullV);
  // Singular values of the stacked system: square roots of those of A^T A.
  c.singular_values = svd.singularValues().cwiseMax(0.0).cwiseSqrt();
  c.rank = 0;
  for (int i = 0; i < 3; ++i) {
    c.rank += c.singular_values[i] >= options.min_singular_ratio * c.singular_values[0];
  }
  const int needed = kind == JointKind::kBall ? 3 : 2;
  if (c.rank < needed) {
    std::ostringstream message;
    message.precision(3);
    message << "the relative motions have rank " << c.rank << " (singular values "
            << c.singular_values.transpose() << "), a " << JointKindName(kind) << " joint needs "
            << needed
            << (kind == JointKind::kBall ? ": the part turns about one axis only"
                                         : ": the part does not turn");
    return Status::Error(message.str());
  }
  if (kind == JointKind::kBall) {
    estimate.centre_m = svd.solve(atb);
    estimate.axis = largest_axis;
    return estimate;
  }
  // The minimum-norm solution in the rank-2 subspace; the axis is the null vector.
  const Eigen::Matrix3d u = svd.matrixU();
  const Eigen::Vector3d s = svd.singularValues();
  Eigen::Vector3d x0 = Eigen::Vector3d::Zero();
  for (int i = 0; i < 2; ++i) x0 += u.col(i) * (u.col(i).dot(atb) / s[i]);
  Eigen::Vector3d axis = u.col(2);
  if (axis.dot(largest_axis) < 0) axis = -axis;
  estimate.axis = axis;
  const auto middle_of_extent = [](std::vector<double> values) {
    std::sort(values.begin(), values.end());
    const auto at = [&](double q) {
      return values[static_cast<size_t>(std::lround(q * static_cast<double>(values.size() - 1)))];
    };
    return 0.5 * (at(0.1) + at(0.9));
  };
  const Eigen::Vector3d& d = hinge.limb_direction;
  const double cos_angle = axis.dot(d);
  if (std::abs(cos_angle) < 0.9) {
    // The limb's long axis through the middle of its points' extent across it, in
    // the direction e of the hinge axis's part normal to the limb.
    Eigen::Vector3d c = hinge.limb_centroid_m;
    if (!hinge.limb_points_m.empty()) {
      const Eigen::Vector3d e = (axis - cos_angle * d).normalized();
      std::vector<double> across;
      across.reserve(hinge.limb_points_m.size());
      for (const Eigen::Vector3d& p : hinge.limb_points_m) across.push_back(e.dot(p - c));
      c += e * middle_of_extent(across);
    }
    // Closest points of x0 + s axis and c + t d: the normal equations of
    // |x0 + s axis - c - t d|^2.
    const Eigen::Vector3d w = x0 - c;
    const double denominator = 1.0 - cos_angle * cos_angle;
    const double along = (cos_angle * d.dot(w) - axis.dot(w)) / denominator;
    estimate.centre_m = x0 + along * axis;
    return estimate;
  }
  if (hinge.boundary_points_m.empty()) {
    return Status::Error(
        "the moving part lies along the hinge axis and no boundary points locate the centre");
  }
  std::vector<double> along;
  along.reserve(hinge.boundary_points_m.size());
  for (const Eigen::Vector3d& p : hinge.boundary_points_m) along.push_back(axis.dot(p - x0));
  estimate.centre_m = x0 + axis * middle_of_extent(along);
  return estimate;
}

double ResidualMm(const Rigid3d& n, const Eigen::Vector3d& x) { return 1e3 * (n * x - x).norm(); }

}  // namespace

StatusOr<JointEstimate> SolveJointFromMotions(JointKind kind, const std::vector<Rigid3d>& relative,
                                              const HingeLocator& hinge,
                                              const JointSolveOptions& options) {
  SFSAT_RETURN_IF_ERROR(options.Check().WithContext("joint solve options"));
  if (relative.size() < 2) {
    return Status::Error("a joint needs the motions of at least 2 frames, got " +
                         std::to_string(relative.size()));
  }
  // Least median of squares over the pairs of frames: the candidate joint of
  // each pair, scored by the median residual over all frames, so that up to
  // half the frames may be lost; its inliers start the refinement below.
  const size_t n = relative.size();
  const auto median_residual = [&](const Eigen::Vector3d& x) {
    std::vector<double> r;
    r.reserve(n);
    for (const Rigid3d& m : relative) r.push_back(ResidualMm(m, x));
    std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
    return r[r.size() / 2];
  };
  double best_median = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best_centre = Eigen::Vector3d::Zero();
  for (size_t a = 0; a < n; ++a) {
    for (size_t b = a + 1; b < n; ++b) {
      std::vector<bool> pair(n, false);
      pair[a] = pair[b] = true;
      StatusOr<JointEstimate> candidate = SolveOnce(kind, relative, pair, hinge, options);
      if (!candidate.ok()) continue;
      const double median = median_residual(candidate->centre_m);
      if (median < best_median) {
        best_median = median;
        best_centre = candidate->centre_m;
      }
    }
  }
  std::vector<bool> keep(n, true);
  if (std::isfinite(best_median)) {
    const double limit = std::max(options.outlier_factor * best_median, options.outlier_floor_mm);
    int kept = 0;
    for (size_t j = 0; j < n; ++j) kept += keep[j] = ResidualMm(relative[j], best_centre) <= limit;
    if (kept < 2) keep.assign(n, true);
  }
  JointEstimate estimate;
  for (size_t pass = 0; pass <= relative.size(); ++pass) {
    SFSAT_ASSIGN_OR_RETURN(estimate, SolveOnce(kind, relative, keep, hinge, options));
    // Drop the worst frame when it lies beyond the limit; one at a time, since a
    // lost frame pulls the whole solution and so every residual.
    std::vector<double> residuals;
    int worst = -1;
    double worst_mm = -1;
    for (size_t j = 0; j < relative.size(); ++j) {
      if (!keep[j]) continue;
      const double r = ResidualMm(relative[j], estimate.centre_m);
      residuals.push_back(r);
      if (r > worst_mm) {
        worst_mm = r;
        worst = static_cast<int>(j);
      }
    }
    std::nth_element(residuals.begin(), residuals.begin() + residuals.size() / 2, residuals.end());
    const double limit = std::max(options.outlier_factor * residuals[residuals.size() / 2],
                                  options.outlier_floor_mm);
    if (worst_mm <= limit || residuals.size() <= 2) break;
    keep[worst] = false;
  }
  double sum_sq = 0;
  int kept = 0;
  for (size_t j = 0; j < relative.size(); ++j) {
    if (!keep[j]) {
      estimate.conditioning.dropped.push_back(static_cast<int>(j));
      continue;
    }
    const double r = ResidualMm(relative[j], estimate.centre_m);
    sum_sq += r * r;
    ++kept;
  }
  estimate.residual_rms_mm = std::sqrt(sum_sq / std::max(kept, 1));
  return estimate;
}

HingeLocator LimbLine(const std::vector<Eigen::Vector3d>& limb_points_m) {
  HingeLocator line;
  if (limb_points_m.size() < 2) return line;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : limb_points_m) mean += p;
  mean /= static_cast<double>(limb_points_m.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : limb_points_m) covariance += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  line.limb_centroid_m = mean;
  line.limb_points_m = limb_points_m;
  line.limb_direction = eigen.eigenvectors().col(2).normalized();  // largest eigenvalue
  return line;
}

}  // namespace sfsat
