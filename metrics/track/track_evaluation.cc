#include "metrics/track/track_evaluation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>

#include "core/geometry/rotation.h"
#include "core/geometry/swing_twist.h"
#include "core/io/output_folder.h"
#include "core/io/text_file.h"
#include "core/model/kinematic_chain.h"
#include "metrics/track/representation_floor.h"
#include "metrics/track/similarity_alignment.h"
#include "metrics/track/true_state.h"

namespace sfsat {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Median(std::vector<double> values) {
  if (values.empty()) return 0;
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  double m = values[mid];
  if (values.size() % 2 == 0)
    m = 0.5 * (m + *std::max_element(values.begin(), values.begin() + mid));
  return m;
}

double WrapDeg(double deg) { return RadToDeg(WrapAngleRad(DegToRad(deg))); }

Eigen::Vector3d AngleAxisDeg(const Eigen::Quaterniond& q) {
  return AngleAxisFromQuaternion(q) * (180.0 / kPi);
}

// The state's angle-axis as the true values are given: angle in [0, pi] (a state may
// wander past pi; the same rotation then has another angle-axis).
Eigen::Vector3d CanonicalAngleAxisDeg(const double* aa) {
  return AngleAxisDeg(QuaternionFromAngleAxis(Eigen::Vector3d(aa[0], aa[1], aa[2])));
}

DofSeries NewDof(const std::string& block, const std::string& name, const std::string& unit) {
  DofSeries dof;
  dof.block = block;
  dof.name = name;
  dof.unit = unit;
  return dof;
}

void AddSample(DofSeries* dof, double estimated, double truth, bool is_angle) {
  dof->estimated.push_back(estimated);
  dof->truth.push_back(truth);
  dof->error.push_back(is_angle ? WrapDeg(estimated - truth) : estimated - truth);
}

}  // namespace

const char* LostRotationRuleName(LostRotationRule rule) {
  return rule == LostRotationRule::kGeodesic ? "geodesic" : "representable";
}

StatusOr<LostRotationRule> ParseLostRotationRule(const std::string& name) {
  for (LostRotationRule rule : {LostRotationRule::kRepresentable, LostRotationRule::kGeodesic}) {
    if (name == LostRotationRuleName(rule)) return rule;
  }
  return Status::Error("lost rotation rule '" + name +
                       "': expected 'representable' (hinge flexion, ball swing) or 'geodesic'");
}

Status TrackEvaluationOptions::Check() const {
  if (!(lost_position_error_mm > 0) || !std::isfinite(lost_position_error_mm)) {
    return Status::Error("lost_position_error_mm: expected a positive number");
  }
  if (!(lost_rotation_error_deg > 0) || !std::isfinite(lost_rotation_error_deg)) {
    return Status::Error("lost_rotation_error_deg: expected a positive number");
  }
  if (lost_min_frames < 1) return Status::Error("lost_min_frames: expected at least 1");
  return floor.Check();
}

ErrorStats ComputeErrorStats(const std::vector<double>& values) {
  ErrorStats stats;
  std::vector<double> abs_values;
  double sum = 0, sum_abs = 0, sum_sq = 0;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    ++stats.count;
    sum += v;
    sum_abs += std::abs(v);
    sum_sq += v * v;
    stats.max = std::max(stats.max, std::abs(v));
    abs_values.push_back(std::abs(v));
  }
  if (stats.count == 0) {
    // Values that are all non-finite have no statistics (n/a in the table, null in
    // metrics.json); no values at all are none to summarise (zeros).
    if (!values.empty()) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      stats.mean = stats.mean_abs = stats.rms = stats.median_abs = stats.max = nan;
    }
    return stats;
  }
  stats.mean = sum / stats.count;
  stats.mean_abs = sum_abs / stats.count;
  stats.rms = std::sqrt(sum_sq / stats.count);
  stats.median_abs = Median(abs_values);
  return stats;
}

const std::vector<LimbDefinition>& CanonicalLimbs() {
  static const std::vector<LimbDefinition> kLimbs = {
      {"left_arm", {"left_shoulder", "left_elbow", "left_wrist"}},
      {"right_arm", {"right_shoulder", "right_elbow", "right_wrist"}},
      {"left_leg", {"left_hip", "left_knee", "left_ankle"}},
      {"right_leg", {"right_hip", "right_knee", "right_ankle"}},
  };
  return kLimbs;
}

StatusOr<std::vector<std::pair<int, Rigid3d>>> ReferencePartMotions(
    const nlohmann::json& provenance) {
  const std::string field = "model_provenance.reference_part_motions";
  if (!provenance.is_object() || !provenance.contains("reference_part_motions")) {
    return Status::Error(field +
                         ": missing. Scoring needs a model whose reference pose is known "
                         "relative to the ground truth's rest pose (the oracle model of "
                         "metrics/oracle records it); this model does not say");
  }
  const nlohmann::json& list = provenance["reference_part_motions"];
  if (!list.is_array()) return Status::Error(field + ": expected an array");
  std::vector<std::pair<int, Rigid3d>> motions;
  for (size_t i = 0; i < list.size(); ++i) {
    const nlohmann::json& item = list[i];
    const std::string where = field + "[" + std::to_string(i) + "]";
    if (!item.is_object() || !item.contains("part") || !item["part"].is_number_integer()) {
      return Status::Error(where + ".part: expected an integer part id");
    }
    const nlohmann::json q = item.value("q_wxyz", nlohmann::json());
    const nlohmann::json t = item.value("t_m", nlohmann::json());
    if (!q.is_array() || q.size() != 4 || !t.is_array() || t.size() != 3) {
      return Status::Error(where + ": expected q_wxyz [w, x, y, z] and t_m [x, y, z]");
    }
    for (const auto& v : q) {
      if (!v.is_number()) return Status::Error(where + ".q_wxyz: expected numbers");
    }
    for (const auto& v : t) {
      if (!v.is_number()) return Status::Error(where + ".t_m: expected numbers");
    }
    Rigid3d m(Eigen::Quaterniond(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(),
                                 q[3].get<double>()),
              Eigen::Vector3d(t[0].get<double>(), t[1].get<double>(), t[2].get<double>()));
    if (!m.rotation.coeffs().allFinite() || std::abs(m.rotation.norm() - 1.0) > 1e-6) {
      return Status::Error(where + ".q_wxyz: expected a unit quaternion");
    }
    if (!m.translation.allFinite()) return Status::Error(where + ".t_m: expected finite numbers");
    m.rotation.normalize();
    motions.emplace_back(item["part"].get<int>(), m);
  }
  return motions;
}

namespace {

// Every tracked frame is a gt frame and has the track's sizes.
Status CheckTrackedFrames(const TrackResult& track, const GroundTruth& gt) {
  const int num_parts = static_cast<int>(track.parts.size());
  for (const TrackFrameRecord& record : track.frames) {
    if (record.frame < 0 || record.frame >= static_cast<int>(gt.frames.size())) {
      return Status::Error("tracked frame " + std::to_string(record.frame) +
                           " is not a frame of the ground truth (" +
                           std::to_string(gt.frames.size()) + " frames)");
    }
    if (static_cast<int>(record.part_motions.size()) != num_parts ||
        static_cast<int>(record.state.size()) != track.NumDof() ||
        record.joint_positions.size() != track.PositionRoles().size()) {
      return Status::Error("tracked frame " + std::to_string(record.frame) +
                           ": sizes do not match the track's structure");
    }
  }
  return Status::Ok();
}

struct PartPair {
  int child = 0, parent = 0;  // part indices
};

// The rotation blocks (torso, then one per joint) and their DOF series, in
// state order; returns each joint's child and parent part.
StatusOr<std::vector<PartPair>> SetUpRotationSeries(const TrackResult& track, MotionErrors* eval) {
  const std::string torso_name = track.dof_layout[0].name;
  {
    JointRotationError torso;
    torso.role = torso_name;
    torso.type = "torso";
    for (const char* axis : {"x", "y", "z"}) {
      torso.dofs.push_back(static_cast<int>(eval->dofs.size()));
      eval->dofs.push_back(NewDof(torso_name, torso_name + "_aa_" + axis, "deg"));
    }
    for (const char* axis : {"x", "y", "z"}) {
      torso.dofs.push_back(static_cast<int>(eval->dofs.size()));
      eval->dofs.push_back(NewDof(torso_name, torso_name + "_t_" + axis, "mm"));
    }
    eval->rotations.push_back(torso);
  }
  std::vector<PartPair> joint_parts;
  for (const ModelJoint& joint : track.joints) {
    JointRotationError r;
    r.role = joint.role;
    r.type = JointTypeName(joint.type);
    if (joint.type == JointType::kBall) {
      for (const char* axis : {"x", "y", "z"}) {
        r.dofs.push_back(static_cast<int>(eval->dofs.size()));
        eval->dofs.push_back(NewDof(joint.role, joint.role + "_aa_" + axis, "deg"));
      }
    } else {
      r.dofs.push_back(static_cast<int>(eval->dofs.size()));
      eval->dofs.push_back(NewDof(joint.role, joint.role + "_angle", "deg"));
    }
    eval->rotations.push_back(r);
    const int child = track.FindPart(joint.child_part_id);
    const int parent = child >= 0 ? track.FindPart(track.parts[child].parent_id) : -1;
    if (child < 0 || parent < 0) {
      return Status::Error("track joint '" + joint.role + "': its parts are not in the track");
    }
    joint_parts.push_back({child, parent});
  }
  return joint_parts;
}

// The position roles that the ground truth has, as (index into
// PositionRoles(), skeleton joint), each with its PositionError series; the
// others go to eval->unmatched_roles.
std::vector<std::pair<int, int>> MatchPositionRoles(const TrackResult& track, const GroundTruth& gt,
                                                    MotionErrors* eval) {
  const std::vector<std::string> roles = track.PositionRoles();
  std::vector<std::pair<int, int>> matched;
  for (size_t k = 0; k < roles.size(); ++k) {
    const int joint = gt.skeleton.FindRole(roles[k]);
    if (joint < 0) {
      eval->unmatched_roles.push_back(roles[k]);
      continue;
    }
    matched.emplace_back(static_cast<int>(k), joint);
    PositionError position;
    position.role = roles[k];
    eval->positions.push_back(position);
  }
  return matched;
}

// Torso: geodesic error, angle-axis and pivot-translation DOFs, pivot error.
void ScoreTorso(const TrackResult& track, const TrackFrameRecord& record,
                const std::vector<Rigid3d>& truth, MotionErrors* eval) {
  const Eigen::Vector3d pivot = track.torso_pivot_in_reference_m;
  const std::vector<Rigid3d>& estimate = record.part_motions;
  JointRotationError& torso = eval->rotations[0];
  torso.geodesic_error_deg.push_back(
      RadToDeg(GeodesicAngleRad(estimate[0].rotation, truth[0].rotation)));
  torso.representable_error_deg.push_back(torso.geodesic_error_deg.back());
  const Eigen::Vector3d true_aa = AngleAxisDeg(truth[0].rotation);
  const Eigen::Vector3d true_t_mm = 1000.0 * (truth[0] * pivot - pivot);
  const Eigen::Vector3d est_aa = CanonicalAngleAxisDeg(record.state.data());
  for (int k = 0; k < 3; ++k) {
    AddSample(&eval->dofs[torso.dofs[k]], est_aa[k], true_aa[k], true);
  }
  for (int k = 0; k < 3; ++k) {
    AddSample(&eval->dofs[torso.dofs[3 + k]], 1000.0 * record.state[3 + k], true_t_mm[k], false);
  }
  eval->torso_pivot_error_mm.push_back(1000.0 * (estimate[0] * pivot - truth[0] * pivot).norm());
}

// The bone axis of each ball joint (reference frame, unit): from the joint to the
// mean of its child part's joints, else of the child part's end sites; NaN when the
// child part carries neither. NaN for hinges, which split about their hinge axis.
std::vector<Eigen::Vector3d> BallBoneAxes(const TrackResult& track) {
  const Eigen::Vector3d undefined = Eigen::Vector3d::Constant(kNaN);
  std::vector<Eigen::Vector3d> axes;
  for (const ModelJoint& joint : track.joints) {
    if (joint.type != JointType::kBall) {
      axes.push_back(undefined);
      continue;
    }
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int count = 0;
    for (const ModelJoint& other : track.joints) {
      const int part = track.FindPart(other.child_part_id);
      if (part >= 0 && track.parts[part].parent_id == joint.child_part_id) {
        sum += other.position_in_reference_m;
        ++count;
      }
    }
    const bool has_child_joints = count > 0;
    for (const ModelEndSite& site : track.end_sites) {
      if (has_child_joints || site.part_id != joint.child_part_id) continue;
      sum += site.position_in_reference_m;
      ++count;
    }
    const Eigen::Vector3d bone =
        count > 0 ? Eigen::Vector3d(sum / count - joint.position_in_reference_m) : undefined;
    axes.push_back(count > 0 && bone.norm() > 1e-9 ? Eigen::Vector3d(bone.normalized())
                                                   : undefined);
  }
  return axes;
}

// The split of a joint's rotation error (file comment of track_evaluation.h).
void ScoreJointSplit(const ModelJoint& joint, const Eigen::Vector3d& bone_axis,
                     const Eigen::Quaterniond& q_est, const Eigen::Quaterniond& q_true,
                     JointRotationError* r) {
  const Eigen::Quaterniond error = (q_true.conjugate() * q_est).normalized();
  if (joint.type == JointType::kHinge) {
    const Eigen::Vector3d axis = joint.hinge_axis_in_reference.normalized();
    const double flexion =
        RadToDeg(WrapAngleRad(TwistAngleRad(q_est, axis) - TwistAngleRad(q_true, axis)));
    r->flexion_error_deg.push_back(flexion);
    r->off_axis_truth_deg.push_back(RadToDeg(SwingAngleRad(q_true, axis)));
    r->off_axis_error_deg.push_back(RadToDeg(SwingAngleRad(error, axis)));
    r->representable_error_deg.push_back(std::abs(flexion));
    return;
  }
  if (!bone_axis.allFinite()) {
    r->swing_error_deg.push_back(kNaN);
    r->twist_error_deg.push_back(kNaN);
    r->representable_error_deg.push_back(r->geodesic_error_deg.back());
    return;
  }
  const double swing = RadToDeg(SwingAngleRad(error, bone_axis));
  r->swing_error_deg.push_back(swing);
  r->twist_error_deg.push_back(RadToDeg(TwistAngleRad(error, bone_axis)));
  r->representable_error_deg.push_back(swing);
}

// Joints: geodesic error of the relative rotation, its split by what the joint
// represents, and its DOFs (angle-axis of a ball joint, the twist angle of a hinge).
void ScoreJoints(const TrackResult& track, const TrackFrameRecord& record,
                 const std::vector<Rigid3d>& truth, const std::vector<PartPair>& joint_parts,
                 const std::vector<Eigen::Vector3d>& bone_axes, MotionErrors* eval) {
  const std::vector<Rigid3d>& estimate = record.part_motions;
  for (size_t j = 0; j < track.joints.size(); ++j) {
    const ModelJoint& joint = track.joints[j];
    JointRotationError& r = eval->rotations[j + 1];
    const auto [child, parent] = joint_parts[j];
    const Eigen::Quaterniond q_est =
        (estimate[parent].rotation.conjugate() * estimate[child].rotation).normalized();
    const Eigen::Quaterniond q_true =
        (truth[parent].rotation.conjugate() * truth[child].rotation).normalized();
    r.geodesic_error_deg.push_back(RadToDeg(GeodesicAngleRad(q_est, q_true)));
    ScoreJointSplit(joint, bone_axes[j], q_est, q_true, &r);
    const int offset = track.dof_layout[j + 1].offset;
    if (joint.type == JointType::kBall) {
      const Eigen::Vector3d true_aa = AngleAxisDeg(q_true);
      const Eigen::Vector3d est_aa = CanonicalAngleAxisDeg(record.state.data() + offset);
      for (int k = 0; k < 3; ++k) {
        AddSample(&eval->dofs[r.dofs[k]], est_aa[k], true_aa[k], true);
      }
    } else {
      const double true_angle =
          RadToDeg(TwistAngleRad(q_true, joint.hinge_axis_in_reference.normalized()));
      AddSample(&eval->dofs[r.dofs[0]], RadToDeg(WrapAngleRad(record.state[offset])), true_angle,
                true);
    }
  }
}

// Positions: per-joint errors, MPJPE and PA-MPJPE (after the best similarity).
void ScorePositions(const TrackFrameRecord& record, const GroundTruthFrame& g,
                    const std::vector<std::pair<int, int>>& matched, MotionErrors* eval) {
  std::vector<Eigen::Vector3d> est_points, true_points;
  double sum_mm = 0;
  for (size_t m = 0; m < matched.size(); ++m) {
    const Eigen::Vector3d& est = record.joint_positions[matched[m].first];
    const Eigen::Vector3d& tru = g.world_from_joint[matched[m].second].translation;
    const double error_mm = 1000.0 * (est - tru).norm();
    eval->positions[m].error_mm.push_back(error_mm);
    sum_mm += error_mm;
    est_points.push_back(est);
    true_points.push_back(tru);
  }
  eval->mpjpe_mm.push_back(matched.empty() ? kNaN : sum_mm / matched.size());
  const std::optional<SimilarityTransform> align = AlignSimilarity(est_points, true_points);
  if (align) {
    double sum = 0;
    for (size_t m = 0; m < est_points.size(); ++m) {
      sum += 1000.0 * ((*align) * est_points[m] - true_points[m]).norm();
    }
    eval->pa_mpjpe_mm.push_back(sum / est_points.size());
  } else {
    eval->pa_mpjpe_mm.push_back(kNaN);
  }
}

// The statistics of every series.
void SummariseErrors(MotionErrors* eval) {
  std::vector<double> all_joint_errors, all_representable;
  for (size_t r = 0; r < eval->rotations.size(); ++r) {
    JointRotationError& rotation = eval->rotations[r];
    rotation.geodesic_stats = ComputeErrorStats(rotation.geodesic_error_deg);
    rotation.flexion_stats = ComputeErrorStats(rotation.flexion_error_deg);
    rotation.off_axis_truth_stats = ComputeErrorStats(rotation.off_axis_truth_deg);
    rotation.off_axis_error_stats = ComputeErrorStats(rotation.off_axis_error_deg);
    rotation.swing_stats = ComputeErrorStats(rotation.swing_error_deg);
    rotation.twist_stats = ComputeErrorStats(rotation.twist_error_deg);
    rotation.representable_stats = ComputeErrorStats(rotation.representable_error_deg);
    if (r > 0) {
      all_joint_errors.insert(all_joint_errors.end(), rotation.geodesic_error_deg.begin(),
                              rotation.geodesic_error_deg.end());
      all_representable.insert(all_representable.end(), rotation.representable_error_deg.begin(),
                               rotation.representable_error_deg.end());
    }
  }
  eval->joint_geodesic_stats = ComputeErrorStats(all_joint_errors);
  eval->joint_representable_stats = ComputeErrorStats(all_representable);
  for (DofSeries& dof : eval->dofs) dof.error_stats = ComputeErrorStats(dof.error);
  eval->torso_pivot_stats = ComputeErrorStats(eval->torso_pivot_error_mm);
  for (PositionError& position : eval->positions) {
    position.stats = ComputeErrorStats(position.error_mm);
  }
  eval->mpjpe_stats = ComputeErrorStats(eval->mpjpe_mm);
  eval->pa_mpjpe_stats = ComputeErrorStats(eval->pa_mpjpe_mm);
}

// Lost intervals per limb: frames where a scored joint of the limb is over
// the position or rotation threshold (the rotation error of the options' rule), in
// runs of at least lost_min_frames.
void FindLostLimbs(const TrackEvaluationOptions& options, const std::vector<int>& frames,
                   MotionErrors* eval) {
  const int num_frames = static_cast<int>(frames.size());
  for (const LimbDefinition& definition : CanonicalLimbs()) {
    LimbLostResult limb;
    limb.limb = definition.name;
    limb.over.assign(num_frames, false);
    for (const std::string& role : definition.roles) {
      bool scored = false;
      for (const PositionError& position : eval->positions) {
        if (position.role != role) continue;
        scored = true;
        for (int i = 0; i < num_frames; ++i) {
          if (position.error_mm[i] > options.lost_position_error_mm) limb.over[i] = true;
        }
      }
      for (size_t r = 1; r < eval->rotations.size(); ++r) {
        if (eval->rotations[r].role != role) continue;
        scored = true;
        const std::vector<double>& rotation_error =
            options.lost_rotation_rule == LostRotationRule::kGeodesic
                ? eval->rotations[r].geodesic_error_deg
                : eval->rotations[r].representable_error_deg;
        for (int i = 0; i < num_frames; ++i) {
          if (rotation_error[i] > options.lost_rotation_error_deg) {
            limb.over[i] = true;
          }
        }
      }
      if (scored) limb.roles.push_back(role);
    }
    if (limb.roles.empty()) continue;
    limb.intervals = FindLostIntervals(frames, limb.over, options.lost_min_frames);
    for (const LostInterval& interval : limb.intervals) limb.num_lost_frames += interval.num_frames;
    eval->limbs.push_back(limb);
  }
}

// Frame status counts and median stage times of the track.
TrackTiming SummariseTiming(const TrackResult& track) {
  TrackTiming timing;
  std::vector<double> total, prepare, sfs, align, iterations, cost;
  for (const TrackFrameRecord& record : track.frames) {
    ++timing.num_frames;
    timing.num_ok += record.status == TrackFrameStatus::kOk;
    timing.num_reinitialised += record.status == TrackFrameStatus::kReinitialised;
    timing.num_failed += record.status == TrackFrameStatus::kFailed;
    total.push_back(record.total_ms);
    prepare.push_back(record.prepare_ms);
    sfs.push_back(record.sfs_ms);
    align.push_back(record.align_ms);
    iterations.push_back(record.lm_iterations);
    cost.push_back(record.final_cost);
    timing.total_s += record.total_ms / 1000.0;
  }
  timing.median_total_ms = Median(total);
  timing.median_prepare_ms = Median(prepare);
  timing.median_sfs_ms = Median(sfs);
  timing.median_align_ms = Median(align);
  timing.median_lm_iterations = Median(iterations);
  timing.median_final_cost = Median(cost);
  return timing;
}

// What scoring a frame of a motion needs beside the motion and the truth.
struct FrameScoring {
  std::vector<PartPair> joint_parts;
  std::vector<Eigen::Vector3d> bone_axes;
  std::vector<std::pair<int, int>> matched;  // MatchPositionRoles
};

void ScoreFrame(const TrackResult& track, const TrackFrameRecord& record,
                const std::vector<Rigid3d>& truth, const GroundTruthFrame& g,
                const FrameScoring& scoring, MotionErrors* errors) {
  ScoreTorso(track, record, truth, errors);
  ScoreJoints(track, record, truth, scoring.joint_parts, scoring.bone_axes, errors);
  ScorePositions(record, g, scoring.matched, errors);
}

// What the floor fit of a track needs in every frame: the model's structure and
// kinematic chain, where its position roles sit, and one target per matched role.
struct FloorSetup {
  ArticulatedModel structure;
  KinematicChain chain;
  std::vector<PositionRolePoint> role_points;  // every position role
  std::vector<PositionTarget> targets;         // the matched roles
};

StatusOr<FloorSetup> SetUpFloor(const TrackResult& track,
                                const std::vector<std::pair<int, int>>& matched) {
  FloorSetup setup;
  setup.structure.parts = track.parts;
  setup.structure.joints = track.joints;
  setup.structure.end_sites = track.end_sites;
  setup.structure.torso_pivot_in_reference_m = track.torso_pivot_in_reference_m;
  StatusOr<KinematicChain> chain = KinematicChain::FromModel(setup.structure);
  if (!chain.ok()) return chain.status().WithContext("representation floor: the track's model");
  setup.chain = std::move(*chain);
  setup.role_points = PositionRolePoints(setup.structure);
  for (const std::pair<int, int>& match : matched) {
    PositionTarget target;
    target.part = setup.role_points[match.first].part;
    target.point_in_reference_m = setup.role_points[match.first].point_in_reference_m;
    setup.targets.push_back(target);
  }
  return setup;
}

// The floor's state for one frame as a track record (state, part motions,
// positions of every role), its cost appended to `floor`.
TrackFrameRecord FitFloorFrame(const std::vector<Rigid3d>& truth, const GroundTruthFrame& g,
                               const std::vector<std::pair<int, int>>& matched,
                               const RepresentationFloorOptions& options, FloorSetup* setup,
                               RepresentationFloorResult* floor) {
  const auto start = std::chrono::steady_clock::now();
  for (size_t m = 0; m < matched.size(); ++m) {
    setup->targets[m].target_in_world_m = g.world_from_joint[matched[m].second].translation;
  }
  const FloorFit fit = FitStateToPositions(
      setup->chain, setup->targets, ProjectMotionsOntoState(setup->structure, truth), options);
  TrackFrameRecord record;
  record.state = fit.state;
  record.part_motions = PartTransformsRigid3d(setup->chain, fit.state);
  for (const PositionRolePoint& point : setup->role_points) {
    record.joint_positions.push_back(record.part_motions[point.part] * point.point_in_reference_m);
  }
  const std::chrono::duration<double, std::milli> elapsed =
      std::chrono::steady_clock::now() - start;
  floor->iterations.push_back(fit.iterations);
  floor->fit_ms.push_back(elapsed.count());
  floor->fit_rms_mm.push_back(1000.0 * fit.rms_residual_m);
  floor->num_not_converged += fit.converged ? 0 : 1;
  return record;
}

void SummariseFloorCost(RepresentationFloorResult* floor) {
  floor->median_fit_ms = Median(floor->fit_ms);
  floor->max_fit_ms = 0;
  floor->total_fit_s = 0;
  for (double ms : floor->fit_ms) {
    floor->max_fit_ms = std::max(floor->max_fit_ms, ms);
    floor->total_fit_s += ms / 1000.0;
  }
}

}  // namespace

StatusOr<TrackEvaluation> EvaluateTrack(const TrackResult& track, const GroundTruth& gt,
                                        const TrackEvaluationOptions& options) {
  SFSAT_RETURN_IF_ERROR(options.Check().WithContext("track evaluation options"));
  TrackEvaluation eval;
  eval.options = options;
  const int num_parts = static_cast<int>(track.parts.size());
  if (num_parts == 0 || track.dof_layout.size() != track.joints.size() + 1) {
    return Status::Error(
        "track result: expected parts and a DOF layout of the torso + one "
        "block per joint");
  }
  SFSAT_ASSIGN_OR_RETURN(const auto reference_motions,
                         ReferencePartMotions(track.model_provenance));
  SFSAT_ASSIGN_OR_RETURN(const TruePartMotionSource truth_parts,
                         ResolveTruePartMotions(track.parts, gt, reference_motions, "track part"));
  SFSAT_RETURN_IF_ERROR(CheckTrackedFrames(track, gt));
  FrameScoring scoring;
  SFSAT_ASSIGN_OR_RETURN(scoring.joint_parts, SetUpRotationSeries(track, &eval));
  scoring.matched = MatchPositionRoles(track, gt, &eval);
  scoring.bone_axes = BallBoneAxes(track);
  std::optional<FloorSetup> floor_setup;
  if (options.representation_floor) {
    SFSAT_ASSIGN_OR_RETURN(floor_setup, SetUpFloor(track, scoring.matched));
    eval.floor.emplace();
    SFSAT_RETURN_IF_ERROR(SetUpRotationSeries(track, &eval.floor->errors).status());
    MatchPositionRoles(track, gt, &eval.floor->errors);
  }

  std::vector<Rigid3d> truth(num_parts);
  for (const TrackFrameRecord& record : track.frames) {
    eval.frames.push_back(record.frame);
    const GroundTruthFrame& g = gt.frames[record.frame];
    for (int p = 0; p < num_parts; ++p) {
      truth[p] = truth_parts.Motion(gt, track.parts, p, record.frame);
    }
    ScoreFrame(track, record, truth, g, scoring, &eval);
    if (floor_setup) {
      const TrackFrameRecord fit =
          FitFloorFrame(truth, g, scoring.matched, options.floor, &*floor_setup, &*eval.floor);
      ScoreFrame(track, fit, truth, g, scoring, &eval.floor->errors);
    }
  }
  SummariseErrors(&eval);
  FindLostLimbs(options, eval.frames, &eval);
  if (eval.floor) {
    SummariseErrors(&eval.floor->errors);
    FindLostLimbs(options, eval.frames, &eval.floor->errors);
    SummariseFloorCost(&*eval.floor);
  }
  eval.timing = SummariseTiming(track);
  return eval;
}

StatusOr<nlohmann::json> ReferencePartMotionsOfFrame(const std::string& sequence_dir, int frame,
                                                     const std::vector<ModelPart>& parts) {
  const std::string gt_dir = (fs::path(sequence_dir) / "gt").string();
  SFSAT_ASSIGN_OR_RETURN(const GroundTruth gt, ReadGroundTruthTables(gt_dir));
  if (frame < 0 || frame >= static_cast<int>(gt.frames.size())) {
    return Status::Error(gt_dir + ": no frame " + std::to_string(frame));
  }
  nlohmann::json motions = nlohmann::json::array();
  const auto add = [&](int part, const Rigid3d& m) {
    motions.push_back({{"part", part},
                       {"q_wxyz", {m.rotation.w(), m.rotation.x(), m.rotation.y(), m.rotation.z()}},
                       {"t_m", {m.translation.x(), m.translation.y(), m.translation.z()}}});
  };
  for (int part = 1; part <= kNumBodyParts; ++part) {
    add(part, gt.frames[frame].part_motion[part - 1]);
  }
  for (const ModelPart& part : parts) {
    const std::string role = TrunkSegmentRole(part.name);
    if (role.empty()) continue;
    StatusOr<std::vector<Rigid3d>> segment = JointRoleMotions(gt, role);
    if (!segment.ok()) return segment.status().WithContext("part '" + part.name + "'");
    add(part.id, (*segment)[frame]);
  }
  return motions;
}

StatusOr<TrackEvaluation> EvaluateTrackDirectory(const std::string& track_dir,
                                                 const std::string& sequence_dir,
                                                 const TrackEvaluationOptions& options) {
  StatusOr<TrackResult> track = ReadTrackResult(track_dir);
  if (!track.ok()) {
    return Status::Error(
        track_dir + " is not a complete track output (sfsat track -o DIR): " + track.message());
  }
  const fs::path gt_dir = fs::path(sequence_dir) / "gt";
  SFSAT_RETURN_IF_ERROR(CheckNotInterrupted(sequence_dir, "sequence"));
  if (!IsDirectory(gt_dir.string())) {
    return Status::Error(gt_dir.string() +
                         ": missing: the sequence has no ground truth (sequences written by "
                         "sfsat render have gt/)");
  }
  SFSAT_ASSIGN_OR_RETURN(const GroundTruth gt, ReadGroundTruthTables(gt_dir.string()));
  nlohmann::json& provenance = track->model_provenance;
  if (provenance.is_object() && !provenance.contains("reference_part_motions")) {
    std::string reference = options.reference_sequence;
    if (reference.empty() && provenance.contains("sequence") &&
        provenance["sequence"].is_string()) {
      reference = provenance["sequence"].get<std::string>();
    }
    const int frame = provenance.contains("frame") && provenance["frame"].is_number_integer()
                          ? provenance["frame"].get<int>()
                          : 0;
    if (!reference.empty()) {
      StatusOr<nlohmann::json> motions =
          ReferencePartMotionsOfFrame(reference, frame, track->parts);
      if (!motions.ok()) {
        return motions.status().WithContext(
            "the model's reference frame (model_provenance.sequence, or --reference-sequence)");
      }
      provenance["reference_part_motions"] = std::move(*motions);
    }
  }
  StatusOr<TrackEvaluation> eval = EvaluateTrack(*track, gt, options);
  if (!eval.ok()) return eval.status().WithContext("scoring " + track_dir);
  return eval;
}

}  // namespace sfsat
