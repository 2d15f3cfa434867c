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
  // The points move with part `part` of the chain (0: a rigid body; 1: the limb
  // of a base-and-limb chain).
  RigidResidualBuilder(const KinematicChain& chain, int part, const RigidAlignmentOptions& options,
                       std::vector<RigidTerm> terms)
      : chain_(chain), part_(part), options_(options), terms_(std::move(terms)) {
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
    const Rigid3d b_from_a = PartTransformsRigid3d(chain_, state)[part_];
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
      problem->AddPartPoints(part_, term.target->cameras[k], &(*term.target_packed)[k],
                             term.inverse, std::move(seen), std::move(colors));
    }
  }

  const KinematicChain& chain_;
  const int part_;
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

// The terms of an alignment of frame a to frame b; packed images and bricks a
// frame lacks are built into the storage.
struct TermStorage {
  std::vector<PackedCameraImage> packed_a, packed_b;
  OccupancyBricks bricks_a, bricks_b;
};

StatusOr<std::vector<RigidTerm>> RigidTerms(const RigidAlignmentFrame& a,
                                            const RigidAlignmentFrame& b,
                                            const RigidAlignmentOptions& options,
                                            const std::string& name, TermStorage* storage) {
  SFSAT_RETURN_IF_ERROR(options.Check().WithContext(name + " options"));
  std::vector<RigidTerm> terms;
  if (options.use_forward) {
    SFSAT_RETURN_IF_ERROR(CheckTermFrames(a, b, options, name + ": forward term"));
    terms.push_back({a.csps, a.hull, BricksOf(a, options.num_threads, &storage->bricks_a),
                     b.observation, PackedOf(b, &storage->packed_b), false});
  }
  if (options.use_backward) {
    SFSAT_RETURN_IF_ERROR(CheckTermFrames(b, a, options, name + ": backward term"));
    terms.push_back({b.csps, b.hull, BricksOf(b, options.num_threads, &storage->bricks_b),
                     a.observation, PackedOf(a, &storage->packed_a), true});
  }
  return terms;
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The torso block's values for the motion m about pivot c:
// x_b = R (x_a - c) + c + t' = R x_a + t, so t' = t - c + R c.
std::vector<double> TorsoBlockValues(const Rigid3d& m, const Eigen::Vector3d& pivot) {
  const Eigen::AngleAxisd rotation(m.rotation.normalized());
  const Eigen::Vector3d angle_axis = rotation.angle() * rotation.axis();
  const Eigen::Vector3d shift = m.translation - pivot + m.rotation * pivot;
  return {angle_axis[0], angle_axis[1], angle_axis[2], shift[0], shift[1], shift[2]};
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
  const auto start = std::chrono::steady_clock::now();
  TermStorage storage;
  SFSAT_ASSIGN_OR_RETURN(std::vector<RigidTerm> terms,
                         RigidTerms(a, b, options, "AlignRigid", &storage));
  // The pivot: the centroid of the points the motion is about (frame a's, or
  // frame b's mapped back when only the backward term is on).
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
  const std::vector<ColoredSurfacePoint>& pivot_points = options.use_forward ? *a.csps : *b.csps;
  for (const ColoredSurfacePoint& p : pivot_points) pivot += p.position_in_world;
  pivot /= static_cast<double>(pivot_points.size());
  if (!options.use_forward) pivot = b_from_a->Inverse() * pivot;
  const KinematicChain chain = KinematicChain::RigidBody(pivot);
  std::vector<double> state = TorsoBlockValues(*b_from_a, pivot);

  RigidResidualBuilder builder(chain, 0, options, std::move(terms));
  StatusOr<RigidAlignmentSummary> summary =
      RunAlignmentLoop(chain, AlignmentLoopSettingsOf(options), {true}, &builder, &state);
  if (!summary.ok()) return summary.status().WithContext("AlignRigid");
  *b_from_a = PartTransformsRigid3d(chain, state)[0];
  summary->solve_time_s = SecondsSince(start);
  return summary;
}

StatusOr<RigidAlignmentSummary> AlignRigidAboutPoint(const RigidAlignmentFrame& a,
                                                     const RigidAlignmentFrame& b,
                                                     const RigidAlignmentOptions& options,
                                                     const Rigid3d& body_b_from_a,
                                                     const Eigen::Vector3d& pivot_in_a,
                                                     Eigen::Quaterniond* rotation_in_a) {
  const auto start = std::chrono::steady_clock::now();
  if (!pivot_in_a.allFinite()) {
    return Status::Error("AlignRigidAboutPoint: the pivot is not finite");
  }
  TermStorage storage;
  SFSAT_ASSIGN_OR_RETURN(std::vector<RigidTerm> terms,
                         RigidTerms(a, b, options, "AlignRigidAboutPoint", &storage));
  // A base part held at body_b_from_a and a limb on a ball joint at the pivot.
  ArticulatedModel two_parts;
  two_parts.parts = {{1, "base", 0}, {2, "limb", 1}};
  ModelJoint joint;
  joint.role = "pivot";
  joint.child_part_id = 2;
  joint.type = JointType::kBall;
  joint.position_in_reference_m = pivot_in_a;
  two_parts.joints = {joint};
  two_parts.torso_pivot_in_reference_m = pivot_in_a;
  SFSAT_ASSIGN_OR_RETURN(const KinematicChain chain, KinematicChain::FromModel(two_parts));
  std::vector<double> state = TorsoBlockValues(body_b_from_a, pivot_in_a);
  const Eigen::AngleAxisd start_rotation(rotation_in_a->normalized());
  const Eigen::Vector3d angle_axis = start_rotation.angle() * start_rotation.axis();
  state.insert(state.end(), {angle_axis[0], angle_axis[1], angle_axis[2]});

  RigidResidualBuilder builder(chain, 1, options, std::move(terms));
  StatusOr<RigidAlignmentSummary> summary =
      RunAlignmentLoop(chain, AlignmentLoopSettingsOf(options), {false, true}, &builder, &state);
  if (!summary.ok()) return summary.status().WithContext("AlignRigidAboutPoint");
  const Eigen::Vector3d aa(state[6], state[7], state[8]);
  *rotation_in_a = aa.norm() > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(aa.norm(), aa.normalized()))
                                 : Eigen::Quaterniond::Identity();
  summary->solve_time_s = SecondsSince(start);
  return summary;
}

}  // namespace sfsat
