#include "tracker/align/rigid_alignment.h"

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>

#include "tracker/align/alignment_costs.h"
#include "tracker/align/kinematic_chain.h"
#include "tracker/align/reverse_visibility.h"
#include "tracker/sfs/hull_visibility.h"

namespace sfsat {
namespace {

// The CSPs of one frame (the source) and where they go: the cameras of the other
// frame (the target).
struct RigidTerm {
  const std::vector<ColoredSurfacePoint>* points = nullptr;  // in the source frame
  const VisualHull* source_hull = nullptr;
  const OccupancyBricks* source_bricks = nullptr;
  const FrameObservation* target = nullptr;
  const std::vector<PackedCameraImage>* target_packed = nullptr;
  bool inverse = false;  // backward: the source is frame b, moved by b_from_a^-1
};

// The rigid aligner's residuals: reverse-approach visibility against each
// frame's own hull (see the header).
class RigidResidualBuilder : public AlignmentResidualBuilder {
 public:
  RigidResidualBuilder(const KinematicChain& chain, const RigidAlignmentOptions& options,
                       std::vector<RigidTerm> terms)
      : chain_(chain), options_(options), terms_(std::move(terms)) {
    for (const RigidTerm& term : terms_) {
      std::vector<Eigen::Vector3d> positions;
      positions.reserve(term.points->size());
      for (const ColoredSurfacePoint& p : *term.points) positions.push_back(p.position_in_world);
      positions_.push_back(std::move(positions));
      target_cameras_.push_back(FrameCameras(*term.target));
    }
  }

  Status AddPointResiduals(const std::vector<double>& state, AlignmentProblem* problem,
                           std::vector<uint8_t>* visibility) override {
    const Rigid3d b_from_a = PartTransformsRigid3d(chain_, state)[0];
    for (size_t t = 0; t < terms_.size(); ++t) {
      AddTerm(t, terms_[t].inverse ? b_from_a.Inverse() : b_from_a, problem, visibility);
    }
    return Status::Ok();
  }

 private:
  // Visibility flags: target camera, then source point.
  void AddTerm(size_t t, const Rigid3d& target_from_source, AlignmentProblem* problem,
               std::vector<uint8_t>* visibility) const {
    const RigidTerm& term = terms_[t];
    const std::vector<ColoredSurfacePoint>& points = *term.points;
    const std::vector<std::vector<uint8_t>> visible =
        HullVisibilityFlags(*term.source_hull, *term.source_bricks,
                            MovedCameras(target_cameras_[t], target_from_source), positions_[t],
                            options_.visibility_start_offset_voxels, options_.num_threads);
    for (size_t k = 0; k < visible.size(); ++k) {
      std::vector<Eigen::Vector3d> seen, colors;
      for (size_t i = 0; i < points.size(); ++i) {
        visibility->push_back(visible[k][i]);
        if (!visible[k][i]) continue;
        seen.push_back(points[i].position_in_world);
        colors.push_back(points[i].color_rgb.cast<double>());
      }
      problem->AddPartPoints(0, term.target->cameras[k], &(*term.target_packed)[k], term.inverse,
                             std::move(seen), std::move(colors));
    }
  }

  const KinematicChain& chain_;
  const RigidAlignmentOptions& options_;
  std::vector<RigidTerm> terms_;
  std::vector<std::vector<Eigen::Vector3d>> positions_;  // per term: its points' positions
  std::vector<std::vector<Camera>> target_cameras_;      // per term: the target's cameras
};

// What a term needs of its frames: CSPs and a hull on the source side, the
// prepared images the enabled terms read on the target side.
Status CheckTermFrames(const RigidAlignmentFrame& source, const RigidAlignmentFrame& target,
                       const RigidAlignmentOptions& options, const std::string& name) {
  if (source.csps == nullptr || source.csps->empty()) {
    return Status::Error(name + ": the source frame has no CSPs");
  }
  if (source.hull == nullptr || source.hull->grid.num_voxels() == 0) {
    return Status::Error(name + ": the source frame has no hull (its points' visibility)");
  }
  if (target.observation == nullptr || target.observation->cameras.empty()) {
    return Status::Error(name + ": the target frame has no prepared cameras");
  }
  for (const PreparedCamera& camera : target.observation->cameras) {
    if (options.use_silhouette && camera.distance_px.empty()) {
      return Status::Error(name + ": camera " + camera.camera.name +
                           " has no distance transform (PrepareOptions.prepare_distance)");
    }
    if (options.use_color && camera.color_rgb.empty()) {
      return Status::Error(name + ": camera " + camera.camera.name +
                           " has no colors (PrepareOptions.prepare_color)");
    }
  }
  return Status::Ok();
}

// The occupancy bricks of a frame's hull: its own, or packed into *storage.
const OccupancyBricks* BricksOf(const RigidAlignmentFrame& frame, int num_threads,
                                OccupancyBricks* storage) {
  if (frame.bricks != nullptr) return frame.bricks;
  *storage = PackOccupancy(frame.hull->grid, num_threads);
  return storage;
}

// The packed images of a frame: its own, or packed into *storage.
const std::vector<PackedCameraImage>* PackedOf(const RigidAlignmentFrame& frame,
                                               std::vector<PackedCameraImage>* storage) {
  if (frame.packed != nullptr && frame.packed->size() == frame.observation->cameras.size()) {
    return frame.packed;
  }
  *storage = PackFrameImages(*frame.observation);
  return storage;
}

}  // namespace

Status RigidAlignmentOptions::Check() const {
  SFSAT_RETURN_IF_ERROR(CheckAlignmentLoopOptions(*this));
  if (!(visibility_start_offset_voxels >= 0.0 && visibility_start_offset_voxels <= 10.0)) {
    return Status::Error("visibility_start_offset_voxels: expected a number in [0, 10]");
  }
  return Status::Ok();
}

RigidAlignmentFrame RigidAlignmentFrameOf(const HullResult& result,
                                          const std::vector<PackedCameraImage>* packed,
                                          const OccupancyBricks* bricks) {
  RigidAlignmentFrame frame;
  frame.observation = &result.observation;
  frame.packed = packed;
  frame.hull = &result.hull;
  frame.bricks = bricks;
  frame.csps = &result.csps.points;
  return frame;
}

bool VisibleAfterMotion(const VoxelGrid& hull_a, const Rigid3d& b_from_a,
                        const Eigen::Vector3d& point_in_a,
                        const Eigen::Vector3d& camera_centre_in_b, double start_offset_voxels) {
  return VisibleThroughHull(hull_a, point_in_a, b_from_a.Inverse() * camera_centre_in_b,
                            start_offset_voxels);
}

StatusOr<RigidAlignmentSummary> AlignRigid(const RigidAlignmentFrame& a,
                                           const RigidAlignmentFrame& b,
                                           const RigidAlignmentOptions& options,
                                           Rigid3d* b_from_a) {
  SFSAT_RETURN_IF_ERROR(options.Check().WithContext("AlignRigid options"));
  if (options.use_forward) {
    SFSAT_RETURN_IF_ERROR(CheckTermFrames(a, b, options, "AlignRigid: forward term"));
  }
  if (options.use_backward) {
    SFSAT_RETURN_IF_ERROR(CheckTermFrames(b, a, options, "AlignRigid: backward term"));
  }
  const auto start = std::chrono::steady_clock::now();
  // The pivot: the centroid of the points the motion is about (frame a's, or
  // frame b's mapped back when only the backward term is on).
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
  const std::vector<ColoredSurfacePoint>& pivot_points = options.use_forward ? *a.csps : *b.csps;
  for (const ColoredSurfacePoint& p : pivot_points) pivot += p.position_in_world;
  pivot /= static_cast<double>(pivot_points.size());
  if (!options.use_forward) pivot = b_from_a->Inverse() * pivot;
  const KinematicChain chain = KinematicChain::RigidBody(pivot);

  // x_b = R (x_a - c) + c + t' = R x_a + t, so t' = t - c + R c.
  const Eigen::AngleAxisd rotation(b_from_a->rotation.normalized());
  const Eigen::Vector3d angle_axis = rotation.angle() * rotation.axis();
  const Eigen::Vector3d shift = b_from_a->translation - pivot + b_from_a->rotation * pivot;
  std::vector<double> state = {angle_axis[0], angle_axis[1], angle_axis[2],
                               shift[0],      shift[1],      shift[2]};

  std::vector<PackedCameraImage> packed_a, packed_b;
  OccupancyBricks bricks_a, bricks_b;
  std::vector<RigidTerm> terms;
  if (options.use_forward) {
    terms.push_back({a.csps, a.hull, BricksOf(a, options.num_threads, &bricks_a), b.observation,
                     PackedOf(b, &packed_b), false});
  }
  if (options.use_backward) {
    terms.push_back({b.csps, b.hull, BricksOf(b, options.num_threads, &bricks_b), a.observation,
                     PackedOf(a, &packed_a), true});
  }
  RigidResidualBuilder builder(chain, options, std::move(terms));
  StatusOr<RigidAlignmentSummary> summary =
      RunAlignmentLoop(chain, AlignmentLoopSettingsOf(options), {true}, &builder, &state);
  if (!summary.ok()) return summary.status().WithContext("AlignRigid");
  *b_from_a = PartTransformsRigid3d(chain, state)[0];
  summary->solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace sfsat
