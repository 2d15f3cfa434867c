#include "tracker/model/one_joint_sfs.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>

#include "core/geometry/rotation.h"
#include "core/util/parallel_for.h"

namespace sfsat {

Status OneJointOptions::Check() const {
  SFSAT_RETURN_IF_ERROR(frames.Check().WithContext("frames"));
  SFSAT_RETURN_IF_ERROR(alignment.Check().WithContext("alignment"));
  SFSAT_RETURN_IF_ERROR(joint.Check().WithContext("joint"));
  if (!(outside_silhouette_px > 0.0)) return Status::Error("outside_silhouette_px: expected > 0");
  if (max_rounds < 1) return Status::Error("max_rounds: expected >= 1");
  if (!(label_change_fraction >= 0.0 && label_change_fraction <= 1.0)) {
    return Status::Error("label_change_fraction: expected a number in [0, 1]");
  }
  if (min_moving_points < 3) return Status::Error("min_moving_points: expected >= 3");
  if (!(boundary_radius_m > 0.0)) return Status::Error("boundary_radius_m: expected > 0");
  if (num_threads < 1) return Status::Error("num_threads: expected >= 1");
  if (!(max_base_turn_deg > 0.0)) return Status::Error("max_base_turn_deg: expected > 0");
  if (!(min_base_explained_fraction >= 0.0 && min_base_explained_fraction <= 1.0)) {
    return Status::Error("min_base_explained_fraction: expected a number in [0, 1]");
  }
  return Status::Ok();
}

namespace {

// The angle (degrees) a motion turns by.
double TurnDeg(const Rigid3d& motion) {
  return RadToDeg(GeodesicAngleRad(motion.rotation, Eigen::Quaterniond::Identity()));
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// How far (pixels) a point of a frame's world lies outside the frame's
// silhouettes: the largest distance-transform value at its projections, over the
// cameras whose image it projects into (0 inside every silhouette).
double SilhouetteExcessPx(const FrameObservation& frame, const Eigen::Vector3d& p_in_world) {
  double excess = 0;
  for (const PreparedCamera& camera : frame.cameras) {
    const std::optional<Eigen::Vector2d> uv = camera.camera.Project(p_in_world);
    if (!uv || !camera.camera.InImage(*uv)) continue;
    const int col =
        std::clamp(static_cast<int>(std::lround(uv->x())), 0, camera.distance_px.cols - 1);
    const int row =
        std::clamp(static_cast<int>(std::lround(uv->y())), 0, camera.distance_px.rows - 1);
    excess = std::max(excess, static_cast<double>(camera.distance_px.at<float>(row, col)));
  }
  return excess;
}

// Per reference point, the largest and the summed squared (capped) excess over
// the frames when moved by motions[j] into frame j.
struct ExcessOverFrames {
  std::vector<double> max_px, sum_sq;
  std::vector<int> frames_within;  // frames where the excess is at most within_px
};

ExcessOverFrames ReferenceExcess(const std::vector<RigidFrame>& frames,
                                 const std::vector<ColoredSurfacePoint>& points,
                                 const std::vector<Rigid3d>& motions, double cap_px,
                                 double within_px, int num_threads) {
  ExcessOverFrames e;
  e.max_px.assign(points.size(), 0.0);
  e.sum_sq.assign(points.size(), 0.0);
  e.frames_within.assign(points.size(), 0);
  const int64_t n = static_cast<int64_t>(points.size());
  ParallelFor(n, NumWorkers(num_threads, n), [&](int64_t i, int) {
    for (size_t j = 1; j < frames.size(); ++j) {
      const double d =
          SilhouetteExcessPx(frames[j].sfs.observation, motions[j] * points[i].position_in_world);
      e.max_px[i] = std::max(e.max_px[i], d);
      e.frames_within[i] += d <= within_px;
      const double c = std::min(d, cap_px);
      e.sum_sq[i] += c * c;
    }
  });
  return e;
}

// The part of each of frame j's points: 0 (base) when the base motion maps it
// back inside every reference silhouette (within threshold_px), else 1 (moving:
// the base does not explain it). Limb points near their rest position count as
// base; they hold the base's motion as well as its own points do.
std::vector<uint8_t> FrameLabels(const RigidFrame& reference, const RigidFrame& frame,
                                 const Rigid3d& base, double threshold_px) {
  const Rigid3d reference_from_base = base.Inverse();
  std::vector<uint8_t> labels(frame.points.size(), 0);
  for (size_t i = 0; i < frame.points.size(); ++i) {
    const Eigen::Vector3d& w = frame.points[i].position_in_world;
    labels[i] =
        SilhouetteExcessPx(reference.sfs.observation, reference_from_base * w) > threshold_px;
  }
  return labels;
}

std::vector<ColoredSurfacePoint> Select(const std::vector<ColoredSurfacePoint>& points,
                                        const std::vector<uint8_t>& labels, uint8_t label) {
  std::vector<ColoredSurfacePoint> out;
  for (size_t i = 0; i < points.size(); ++i) {
    if (labels[i] == label) out.push_back(points[i]);
  }
  return out;
}

// Aligns the reference's points `from` to the frame's points `to` (either may be
// a subset), starting from and updating *motion. The backward term is dropped
// when the frame has too few points of the part.
StatusOr<ReferenceAlignmentSummary> AlignPart(const RigidFrame& reference,
                                              const std::vector<ColoredSurfacePoint>& from,
                                              const RigidFrame& frame,
                                              const std::vector<ColoredSurfacePoint>& to,
                                              RigidAlignmentOptions options, int min_points,
                                              const std::string& where, Rigid3d* motion) {
  RigidAlignmentFrame a = reference.AlignmentFrame();
  RigidAlignmentFrame b = frame.AlignmentFrame();
  a.csps = &from;
  b.csps = &to;
  if (static_cast<int>(to.size()) < min_points) options.use_backward = false;
  StatusOr<RigidAlignmentSummary> aligned = AlignRigid(a, b, options, motion);
  if (!aligned.ok()) return aligned.status().WithContext(where);
  return SummarizeAlignment(*aligned, options);
}

// The points of either part within radius of a point of the other.
std::vector<Eigen::Vector3d> BoundaryPoints(const std::vector<ColoredSurfacePoint>& points,
                                            const std::vector<uint8_t>& moving, double radius_m) {
  const double r2 = radius_m * radius_m;
  std::vector<Eigen::Vector3d> boundary;
  for (size_t i = 0; i < points.size(); ++i) {
    for (size_t k = 0; k < points.size(); ++k) {
      if (moving[k] == moving[i]) continue;
      if ((points[i].position_in_world - points[k].position_in_world).squaredNorm() <= r2) {
        boundary.push_back(points[i].position_in_world);
        break;
      }
    }
  }
  return boundary;
}

// The constant-velocity prediction of the moving part's motion in frame j from
// its motion relative to the base in the two frames before.
Rigid3d PredictLimb(const std::vector<OneJointFrame>& frames, size_t j) {
  const Rigid3d& base = frames[j].base_from_reference;
  if (j < 2)
    return base * frames[j - 1].base_from_reference.Inverse() * frames[j - 1].limb_from_reference;
  const Rigid3d n1 =
      frames[j - 1].base_from_reference.Inverse() * frames[j - 1].limb_from_reference;
  const Rigid3d n2 =
      frames[j - 2].base_from_reference.Inverse() * frames[j - 2].limb_from_reference;
  return base * (n1 * n2.Inverse() * n1);
}

// Runs fn(j) for the frames j = 1 .. num_frames - 1 on num_threads threads;
// the error of the first failing frame in frame order.
Status ForFrames(size_t num_frames, int num_threads, const std::function<Status(size_t)>& fn) {
  std::vector<Status> status(num_frames, Status::Ok());
  const int64_t n = static_cast<int64_t>(num_frames) - 1;
  ParallelFor(n, NumWorkers(num_threads, n), [&](int64_t i, int) { status[i + 1] = fn(i + 1); });
  for (const Status& s : status) SFSAT_RETURN_IF_ERROR(s);
  return Status::Ok();
}

}  // namespace

StatusOr<OneJointResult> EstimateOneJoint(const TurntableInput& input, JointKind kind,
                                          const OneJointOptions& options,
                                          const OneJointProgress& progress) {
  SFSAT_RETURN_IF_ERROR(options.Check().WithContext("one-joint options"));
  SFSAT_RETURN_IF_ERROR(ValidateTurntableInput(input));
  const auto start = std::chrono::steady_clock::now();
  const auto say = [&](const std::string& message) {
    if (progress) progress(message);
  };
  OneJointResult result;
  const size_t num_frames = input.frames.size();
  say("preparing " + std::to_string(num_frames) + " frames");
  // Frames are independent: prepared num_threads at a time.
  std::vector<std::optional<StatusOr<RigidFrame>>> prepared(num_frames);
  ParallelFor(
      static_cast<int64_t>(num_frames),
      NumWorkers(options.num_threads, static_cast<int64_t>(num_frames)), [&](int64_t j, int) {
        const TurntableFrameImages& f = input.frames[j];
        prepared[j] = PrepareRigidFrame(f.frame, f.rig, f.images_bgr, f.masks, options.frames);
      });
  std::vector<RigidFrame> frames;
  frames.reserve(num_frames);
  for (std::optional<StatusOr<RigidFrame>>& frame : prepared) {
    if (!frame->ok()) return frame->status();
    frames.push_back(std::move(**frame));
  }
  prepared.clear();
  result.prepare_time_s = SecondsSince(start);
  const RigidFrame& reference = frames[0];
  result.reference_points = reference.points;
  result.frames.resize(num_frames);
  for (size_t j = 0; j < num_frames; ++j) result.frames[j].frame = frames[j].frame;

  const auto align_start = std::chrono::steady_clock::now();
  std::vector<uint8_t> moving(reference.points.size(), 0);
  std::vector<uint8_t> base_labels = moving;  // reference points used by the base
  const double threshold = options.outside_silhouette_px;
  for (int round = 0; round < options.max_rounds; ++round) {
    const bool first = round == 0;
    say("round " + std::to_string(round + 1) + ": base motions");
    // The base barely moves (sway): every frame starts from the identity, in
    // every round (an estimate that followed the moving part, as the base does
    // under a twist of the upper body, is not a start), so the frames are
    // independent and align num_threads at a time. all_points: every point of
    // both frames (the first round, before any labels); otherwise the frame's
    // points are labelled by the last base estimate when it is a plausible sway.
    const auto align_base = [&](bool all_points) {
      const std::vector<ColoredSurfacePoint> reference_base =
          Select(reference.points, base_labels, 0);
      return ForFrames(num_frames, options.num_threads, [&](size_t j) -> Status {
        OneJointFrame& f = result.frames[j];
        // A last estimate that turned further than the base can sway followed the
        // moving part: the frame's points are then labelled by the identity.
        const bool plausible = TurnDeg(f.base_from_reference) <= options.max_base_turn_deg;
        const std::vector<uint8_t> labels =
            all_points ? std::vector<uint8_t>(frames[j].points.size(), 0)
                       : FrameLabels(reference, frames[j],
                                     plausible ? f.base_from_reference : Rigid3d(), threshold);
        const std::vector<ColoredSurfacePoint> to = Select(frames[j].points, labels, 0);
        f.num_base_csps = static_cast<int>(to.size());
        f.base_from_reference = Rigid3d();
        SFSAT_ASSIGN_OR_RETURN(
            f.base_alignment,
            AlignPart(reference, reference_base, frames[j], to, options.alignment,
                      options.frames.min_points, "frame " + std::to_string(f.frame) + ", base part",
                      &f.base_from_reference));
        return Status::Ok();
      });
    };
    SFSAT_RETURN_IF_ERROR(align_base(first));
    std::vector<Rigid3d> base_motions, limb_motions;
    for (const OneJointFrame& f : result.frames) {
      base_motions.push_back(f.base_from_reference);
      limb_motions.push_back(f.limb_from_reference);
    }
    // Labels of the reference points.
    const ExcessOverFrames base_excess = ReferenceExcess(
        frames, reference.points, base_motions, 4 * threshold, threshold, options.num_threads);
    std::vector<uint8_t> labels(reference.points.size(), 0);
    if (first) {
      for (size_t i = 0; i < labels.size(); ++i) labels[i] = base_excess.max_px[i] > threshold;
    } else {
      const ExcessOverFrames limb_excess = ReferenceExcess(
          frames, reference.points, limb_motions, 4 * threshold, threshold, options.num_threads);
      for (size_t i = 0; i < labels.size(); ++i) {
        labels[i] =
            base_excess.max_px[i] > threshold && limb_excess.sum_sq[i] < base_excess.sum_sq[i];
      }
    }
    int changed = 0, num_moving = 0;
    for (size_t i = 0; i < labels.size(); ++i) {
      changed += labels[i] != moving[i];
      num_moving += labels[i];
    }
    if (!first) result.label_changes.push_back(static_cast<double>(changed) / labels.size());
    bool swapped = false;
    double largest_base_turn_deg = 0;
    for (const OneJointFrame& f : result.frames) {
      largest_base_turn_deg = std::max(largest_base_turn_deg, TurnDeg(f.base_from_reference));
    }
    if (first && largest_base_turn_deg > options.max_base_turn_deg) {
      // The first alignment followed the part that moves (the upper body of the
      // waist exercise, the larger part): its motions are the moving part's, the
      // labels swap, and the base aligns afresh from the identity.
      for (uint8_t& l : labels) l = !l;
      num_moving = static_cast<int>(labels.size()) - num_moving;
      for (OneJointFrame& f : result.frames) {
        f.limb_from_reference = f.base_from_reference;
        f.limb_alignment = f.base_alignment;
        f.base_from_reference = Rigid3d();
      }
      swapped = true;
    }
    moving = labels;
    base_labels = labels;
    result.num_moving = num_moving;
    if (swapped) SFSAT_RETURN_IF_ERROR(align_base(false));
    if (num_moving < options.min_moving_points) {
      return Status::Error("only " + std::to_string(num_moving) + " of the reference frame's " +
                           std::to_string(labels.size()) + " CSPs move with the limb (at least " +
                           std::to_string(options.min_moving_points) +
                           " needed): does the exercise move the joint?");
    }
    say("round " + std::to_string(round + 1) + ": " + std::to_string(num_moving) +
        " moving points; moving part motions");
    const std::vector<ColoredSurfacePoint> reference_limb = Select(reference.points, moving, 1);
    const auto align_limb = [&](size_t j) -> Status {
      OneJointFrame& f = result.frames[j];
      if (first && !swapped) f.limb_from_reference = PredictLimb(result.frames, j);
      const std::vector<uint8_t> frame_labels =
          FrameLabels(reference, frames[j], f.base_from_reference, threshold);
      const std::vector<ColoredSurfacePoint> to = Select(frames[j].points, frame_labels, 1);
      f.num_limb_csps = static_cast<int>(to.size());
      SFSAT_ASSIGN_OR_RETURN(
          f.limb_alignment,
          AlignPart(reference, reference_limb, frames[j], to, options.alignment,
                    options.frames.min_points, "frame " + std::to_string(f.frame) + ", moving part",
                    &f.limb_from_reference));
      return Status::Ok();
    };
    // The first round follows the limb frame by frame (each start is predicted
    // from the frames before); later rounds start every frame from its last
    // estimate, independently.
    SFSAT_RETURN_IF_ERROR(
        ForFrames(num_frames, first && !swapped ? 1 : options.num_threads, align_limb));
    result.num_rounds = round + 1;
    if (!first && result.label_changes.back() <= options.label_change_fraction) break;
  }
  result.align_time_s = SecondsSince(align_start);
  result.moving = moving;
  for (const OneJointFrame& f : result.frames) {
    // The base only sways: a base that turns further does not stand still.
    const double turn_deg = TurnDeg(f.base_from_reference);
    if (turn_deg > options.max_base_turn_deg) {
      std::ostringstream message;
      message.precision(3);
      message << "the base turns by " << turn_deg << " deg in frame " << f.frame
              << " (a sway is at most " << options.max_base_turn_deg
              << " deg): the subject does not stand still apart from one joint (does it move "
                 "as a whole, or does more than one joint move?)";
      return Status::Error(message.str());
    }
  }
  {
    // The base motions must explain the base: a subject that moves as a whole (a
    // turntable) or with more than one joint leaves base points outside the
    // silhouettes in many frames (noise only in a few).
    std::vector<Rigid3d> base_motions;
    for (const OneJointFrame& f : result.frames) base_motions.push_back(f.base_from_reference);
    const ExcessOverFrames excess = ReferenceExcess(frames, reference.points, base_motions,
                                                    4 * threshold, threshold, options.num_threads);
    int base = 0;
    int64_t explained = 0;
    for (size_t i = 0; i < moving.size(); ++i) {
      if (moving[i]) continue;
      ++base;
      explained += excess.frames_within[i];
    }
    const int64_t pairs = static_cast<int64_t>(base) * static_cast<int64_t>(num_frames - 1);
    result.base_explained_fraction = pairs > 0 ? static_cast<double>(explained) / pairs : 0.0;
    if (result.base_explained_fraction < options.min_base_explained_fraction) {
      std::ostringstream message;
      message.precision(3);
      message << "the base motions keep the base's " << base << " points inside every "
              << "silhouette in only " << 100.0 * result.base_explained_fraction
              << " % of the frames (at least " << 100.0 * options.min_base_explained_fraction
              << " % expected): the subject does not stand still apart from one joint (does it "
                 "move as a whole, or does more than one joint move?)";
      return Status::Error(message.str());
    }
  }
  std::vector<Eigen::Vector3d> limb_points;
  for (size_t i = 0; i < moving.size(); ++i) {
    if (moving[i]) limb_points.push_back(reference.points[i].position_in_world);
  }
  HingeLocator hinge = LimbLine(limb_points);
  hinge.boundary_points_m = BoundaryPoints(reference.points, moving, options.boundary_radius_m);
  result.num_boundary_points = static_cast<int>(hinge.boundary_points_m.size());
  std::vector<Rigid3d> relative;
  for (size_t j = 1; j < num_frames; ++j) {
    relative.push_back(result.frames[j].base_from_reference.Inverse() *
                       result.frames[j].limb_from_reference);
  }
  SFSAT_ASSIGN_OR_RETURN(result.joint, SolveJointFromMotions(kind, relative, hinge, options.joint));
  result.total_time_s = SecondsSince(start);
  return result;
}

}  // namespace sfsat
