// Scoring a tracked motion (core/track/track_result.h) against a sequence's
// ground truth (core/ground_truth/ground_truth.h).
//
// Frames. The tracker's motions M_p(t) map the model's reference frame to the world;
// the ground truth's D_p(t) map the avatar's rest pose to the world. The model
// knows D_p(ref), the true motion from rest to its reference frame
// (model_provenance.reference_part_motions, written by the oracle model builder),
// so the true motion in the tracker's terms is
//   M_p_true(t) = D_p(t) * D_p(ref)^-1.
// A model built from images (`sfsat model build`) does not know D_p(ref); it
// records its reference sequence and frame (provenance.sequence, .frame), and
// EvaluateTrackDirectory reads them from that sequence's gt/. A model with
// neither cannot be scored (its reference pose is unknown relative to the
// ground truth): the evaluation says so.
//
// What is measured, per tracked frame (frame numbers index gt/ frames):
//  - joint rotation: Q_b = R(M_a)^-1 R(M_b) for each joint (parent a, child b),
//    estimated (from part_motions) vs true: geodesic angle |log(Q_est^-1 Q_true)|;
//    for the torso the geodesic angle between R(M_torso) estimated and true;
//  - the rotation error split by what the joint can represent (swing_twist.h),
//    with E = Q_true^-1 Q_est (the estimate relative to the truth):
//    hinge about the model's axis h: flexion error = twist(Q_est, h) - twist(Q_true,
//    h) (signed, wrapped), the truth's off-axis residual = swing angle of Q_true
//    about h (what no hinge angle can reach), and the error's off-axis part = swing
//    angle of E about h (equal to the truth's for an estimate that is a pure hinge);
//    ball joint with bone axis u (reference frame, from the joint to the mean of the
//    child part's joints, else of its end sites): swing error = angle between Q_est u
//    and Q_true u (the bone direction), twist error = twist(E, u) (signed). The
//    representable error is |flexion error| for a hinge, the swing error for a ball,
//    the geodesic error for the torso;
//  - per DOF (for plots and per-axis errors), estimated from the state vector:
//    ball joints the 3 angle-axis components of Q_b (reference world axes),
//    hinges the signed angle about the hinge axis (the true value is the twist of
//    the true Q_b about the model's hinge axis: core/geometry/swing_twist.h), the
//    torso its angle-axis (3) and the translation of its pivot (3, M(c) - c);
//    the estimate is put in the truth's canonical form (angle-axis with angle in
//    [0, 180] deg, hinge angles wrapped to (-180, 180]) and errors are
//    estimated - true, angles wrapped to (-180, 180] deg;
//  - torso pivot position error |M_est(c) - M_true(c)| (mm);
//  - positions of the position roles (joints moved by their parent part, end
//    sites moved by their part) vs gt/poses.csv rows of that role: MPJPE per frame
//    (mean over roles) and PA-MPJPE (the same after the similarity Procrustes
//    alignment of the frame's estimated positions onto the true ones);
//  - the representation floor (metrics/track/representation_floor.h): per frame the
//    model's own DOF fitted to the true positions of its position roles, scored as
//    above; the errors the model class forces on any tracker;
//  - lost intervals per limb (metrics/track/lost_intervals.h): a limb is over
//    threshold in a frame when any of its roles' position error exceeds
//    lost_position_error_mm or any of its joints' rotation error exceeds
//    lost_rotation_error_deg, the rotation error being the representable one
//    (LostRotationRule::kRepresentable, default) or the geodesic one (kGeodesic);
//  - timing and status counts from frames.csv.
// Units: degrees and millimetres in the results (the `_deg` / `_mm` fields).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/ground_truth/ground_truth.h"
#include "core/track/track_result.h"
#include "core/util/status.h"
#include "metrics/track/lost_intervals.h"
#include "metrics/track/representation_floor.h"

namespace sfsat {

// Which rotation error counts toward a lost limb.
enum class LostRotationRule {
  // Hinges their flexion error, ball joints their swing error: what the model can
  // represent. A twist the model cannot follow (a forearm twisted about its bone,
  // a hinge axis off the truth's) does not make a limb lost.
  kRepresentable,
  // The full geodesic error of every joint, twist included.
  kGeodesic,
};
const char* LostRotationRuleName(LostRotationRule rule);  // "representable" / "geodesic"
// Parses a rule name; the error lists the names.
StatusOr<LostRotationRule> ParseLostRotationRule(const std::string& name);

struct TrackEvaluationOptions {
  // A limb is over threshold in a frame when one of its roles is farther than this
  // from the truth. Larger forgives more.
  double lost_position_error_mm = 50.0;
  // ... or one of its joints' rotation error (of lost_rotation_rule) exceeds this
  // (30 deg).
  double lost_rotation_error_deg = 30.0;
  // Which rotation error lost_rotation_error_deg bounds (representable: hinge
  // flexion, ball swing; geodesic: the whole rotation, twist included).
  LostRotationRule lost_rotation_rule = LostRotationRule::kRepresentable;
  // Fit the representation floor (true): a few ms per frame. False skips it.
  bool representation_floor = true;
  RepresentationFloorOptions floor;
  // A run of over-threshold frames counts as lost from this length on (3): shorter
  // runs are glitches.
  int lost_min_frames = 3;
  // The sequence whose frame is the model's reference frame, for a model that
  // does not record its reference part motions (a model built from images):
  // empty takes the model's provenance.sequence. Its gt/ at provenance.frame
  // gives D_p(ref).
  std::string reference_sequence;

  Status Check() const;
};

// Summary of an error series, in the series' unit (only finite values count; all
// NaN when every value is non-finite, all zero when there are no values). For
// non-negative errors (geodesic, distances) mean == mean_abs.
struct ErrorStats {
  int count = 0;
  double mean = 0;  // signed: a bias shows here
  double mean_abs = 0;
  double rms = 0;
  double median_abs = 0;
  double max = 0;  // of absolute values
};
ErrorStats ComputeErrorStats(const std::vector<double>& values);

// One DOF over time, in its display unit.
struct DofSeries {
  std::string block;  // DOF block name: "torso", "left_shoulder", "left_elbow"
  std::string name;   // "torso_aa_x", "torso_t_z", "left_shoulder_aa_y", "left_elbow_angle"
  std::string unit;   // "deg" or "mm"
  std::vector<double> estimated;  // per tracked frame
  std::vector<double> truth;
  std::vector<double> error;  // estimated - truth (angles wrapped to (-180, 180])
  ErrorStats error_stats;
};

// The rotation of one DOF block (the torso or a joint).
// The split series are per tracked frame for the joint kind they belong to and
// empty for the others (see the file comment for their definitions).
struct JointRotationError {
  std::string role;                        // "torso" (the root block) or the joint's role
  std::string type;                        // "torso", "ball" or "hinge"
  std::vector<double> geodesic_error_deg;  // per tracked frame
  ErrorStats geodesic_stats;
  // Hinge: signed flexion error about the model's hinge axis, the truth's off-axis
  // residual and the error's off-axis part (both unsigned).
  std::vector<double> flexion_error_deg;
  std::vector<double> off_axis_truth_deg;
  std::vector<double> off_axis_error_deg;
  ErrorStats flexion_stats, off_axis_truth_stats, off_axis_error_stats;
  // Ball: swing error (the bone direction's angle) and signed twist error about the
  // bone axis (NaN when the child part has no joint or end site to define the bone).
  std::vector<double> swing_error_deg;
  std::vector<double> twist_error_deg;
  ErrorStats swing_stats, twist_stats;
  // |flexion| (hinge), swing (ball), geodesic (torso): per tracked frame.
  std::vector<double> representable_error_deg;
  ErrorStats representable_stats;
  std::vector<int> dofs;  // indices into MotionErrors::dofs
};

struct PositionError {
  std::string role;
  std::vector<double> error_mm;  // per tracked frame
  ErrorStats stats;
};

struct LimbLostResult {
  std::string limb;                // "left_arm"
  std::vector<std::string> roles;  // the roles of the limb that were scored
  std::vector<bool> over;          // per tracked frame
  std::vector<LostInterval> intervals;
  int num_lost_frames = 0;
};

struct TrackTiming {
  int num_frames = 0;
  int num_ok = 0;
  int num_reinitialised = 0;
  int num_failed = 0;
  double median_total_ms = 0;
  double median_prepare_ms = 0;
  double median_sfs_ms = 0;
  double median_align_ms = 0;
  double total_s = 0;  // sum of total_ms
  double median_lm_iterations = 0;
  double median_final_cost = 0;
};

// The errors of one motion of the model (the tracker's, or the floor's) against the
// truth, per tracked frame.
struct MotionErrors {
  std::vector<JointRotationError> rotations;  // torso first, then joints in model order
  std::vector<DofSeries> dofs;                // state order
  std::vector<double> torso_pivot_error_mm;   // per frame
  ErrorStats torso_pivot_stats;
  std::vector<PositionError> positions;      // position roles found in the ground truth
  std::vector<std::string> unmatched_roles;  // position roles the ground truth lacks
  std::vector<double> mpjpe_mm;              // per frame
  std::vector<double> pa_mpjpe_mm;           // per frame (NaN when < 3 roles)
  ErrorStats mpjpe_stats;
  ErrorStats pa_mpjpe_stats;
  ErrorStats joint_geodesic_stats;       // all joints (not the torso), all frames
  ErrorStats joint_representable_stats;  // all joints: hinge |flexion|, ball swing
  std::vector<LimbLostResult> limbs;     // limbs with at least one scored role
};

// The representation floor of a sequence and model: the errors of the model's
// best fit to the true positions, and what the fit cost.
struct RepresentationFloorResult {
  MotionErrors errors;
  std::vector<int> iterations;     // per tracked frame
  std::vector<double> fit_ms;      // per tracked frame (projection + solve)
  std::vector<double> fit_rms_mm;  // per tracked frame: RMS residual over the roles
  int num_not_converged = 0;       // frames whose solve did not meet its tolerances
  double median_fit_ms = 0, max_fit_ms = 0, total_fit_s = 0;
};

// The tracker's errors (the MotionErrors base), the floor's beside them, and what the
// track cost.
struct TrackEvaluation : MotionErrors {
  TrackEvaluationOptions options;
  std::vector<int> frames;  // tracked frame numbers
  // Set when options.representation_floor.
  std::optional<RepresentationFloorResult> floor;
  TrackTiming timing;
};

// The canonical limbs: left_arm (left_shoulder, left_elbow, left_wrist), right_arm,
// left_leg (left_hip, left_knee, left_ankle), right_leg.
struct LimbDefinition {
  const char* name;
  std::vector<std::string> roles;
};
const std::vector<LimbDefinition>& CanonicalLimbs();

// D_p(ref) per part id from model_provenance.reference_part_motions
// ([{"part", "q_wxyz", "t_m"}]); errors name the field.
StatusOr<std::vector<std::pair<int, Rigid3d>>> ReferencePartMotions(
    const nlohmann::json& model_provenance);

// Scores `track` against `gt`. Fails when the model has no reference part motions,
// a part is not a body part of the ground truth (ids and names of body_model.h),
// or a tracked frame is beyond the ground truth's frames.
StatusOr<TrackEvaluation> EvaluateTrack(const TrackResult& track, const GroundTruth& gt,
                                        const TrackEvaluationOptions& options);

// The true part motions of the 9 body parts, and of the trunk segments among
// `parts` (torso_<role>), at a frame of a sequence's gt/, as
// model_provenance.reference_part_motions.
StatusOr<nlohmann::json> ReferencePartMotionsOfFrame(const std::string& sequence_dir, int frame,
                                                     const std::vector<ModelPart>& parts);

// Reads DIR (ReadTrackResult) and SEQUENCE/gt (ReadGroundTruthTables) and scores;
// a model without reference part motions takes them from its reference
// sequence (TrackEvaluationOptions::reference_sequence).
// Errors say which of the two is wrong ("not a complete track output", "the
// sequence has no gt/").
StatusOr<TrackEvaluation> EvaluateTrackDirectory(const std::string& track_dir,
                                                 const std::string& sequence_dir,
                                                 const TrackEvaluationOptions& options);

}  // namespace sfsat
