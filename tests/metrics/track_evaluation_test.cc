#include "metrics/track/track_evaluation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <random>

#include "core/geometry/swing_twist.h"
#include "tests/testing/track_test_scene.h"

namespace sfsat {
namespace {

namespace fs = std::filesystem;
using testing::MakeTrackScene;
using testing::SetState;
using testing::TrackScene;

const JointRotationError& Rotation(const TrackEvaluation& e, const std::string& role) {
  for (const JointRotationError& r : e.rotations) {
    if (r.role == role) return r;
  }
  ADD_FAILURE() << "no rotation " << role;
  return e.rotations[0];
}

const PositionError& Position(const TrackEvaluation& e, const std::string& role) {
  for (const PositionError& p : e.positions) {
    if (p.role == role) return p;
  }
  ADD_FAILURE() << "no position " << role;
  return e.positions[0];
}

const DofSeries& Dof(const TrackEvaluation& e, const std::string& name) {
  for (const DofSeries& d : e.dofs) {
    if (d.name == name) return d;
  }
  ADD_FAILURE() << "no dof " << name;
  return e.dofs[0];
}

TrackEvaluation Evaluate(const TrackScene& scene, const TrackEvaluationOptions& options = {}) {
  StatusOr<TrackEvaluation> e = EvaluateTrack(scene.track, scene.gt, options);
  EXPECT_TRUE(e.ok()) << e.message();
  return e.ok() ? *e : TrackEvaluation();
}

TEST(TrackEvaluationTest, TrackBuiltFromTheTruthScoresZero) {
  const TrackScene scene = MakeTrackScene(6);
  const TrackEvaluation e = Evaluate(scene);
  ASSERT_EQ(e.frames.size(), 6u);
  ASSERT_EQ(e.rotations.size(), 9u);  // torso + 8 joints
  EXPECT_EQ(e.rotations[0].type, "torso");
  for (const JointRotationError& r : e.rotations) {
    EXPECT_LT(r.geodesic_stats.max, 1e-5) << r.role;
    EXPECT_EQ(r.geodesic_stats.count, 6) << r.role;
  }
  ASSERT_EQ(e.dofs.size(), 22u);
  for (const DofSeries& d : e.dofs) {
    EXPECT_LT(d.error_stats.max, 1e-5) << d.name;
    ASSERT_EQ(d.truth.size(), 6u);
  }
  // The truth moves: the DOFs are not trivially zero (except at the reference frame).
  EXPECT_GT(ComputeErrorStats(Dof(e, "left_elbow_angle").truth).max, 10.0);
  EXPECT_GT(ComputeErrorStats(Dof(e, "torso_t_x").truth).max, 10.0);
  EXPECT_LT(ComputeErrorStats(Dof(e, "left_knee_angle").truth).max, 180.0);
  EXPECT_NEAR(Dof(e, "right_shoulder_aa_y").truth[scene.reference_frame], 0.0, 1e-9);
  EXPECT_LT(e.torso_pivot_stats.max, 1e-6);
  ASSERT_EQ(e.positions.size(), 14u);  // 8 joints + 6 end sites
  EXPECT_TRUE(e.unmatched_roles.empty());
  for (const PositionError& p : e.positions) EXPECT_LT(p.stats.max, 1e-6) << p.role;
  EXPECT_LT(e.mpjpe_stats.max, 1e-6);
  EXPECT_LT(e.pa_mpjpe_stats.max, 1e-6);
  EXPECT_EQ(e.pa_mpjpe_stats.count, 6);
  ASSERT_EQ(e.limbs.size(), 4u);
  for (const LimbLostResult& limb : e.limbs) {
    EXPECT_TRUE(limb.intervals.empty()) << limb.limb;
    EXPECT_EQ(limb.roles.size(), 3u) << limb.limb;
  }
  EXPECT_EQ(e.timing.num_frames, 6);
  EXPECT_EQ(e.timing.num_ok, 6);
  EXPECT_DOUBLE_EQ(e.timing.median_total_ms, 82.5);
  EXPECT_DOUBLE_EQ(e.timing.median_sfs_ms, 35.0);
  EXPECT_DOUBLE_EQ(e.timing.median_align_ms, 46.5);
  EXPECT_NEAR(e.timing.total_s, (80 + 81 + 82 + 83 + 84 + 85) / 1000.0, 1e-12);
}

// The scene's track with a trunk segment at its chest joint (body_model.h). The
// scene never bends the chest, so the segment's true joint rotation is the identity
// and its true motion, that of the chest joint, is the torso's.
TrackScene WithChestSegment(const TrackScene& paper) {
  TrackScene scene = paper;
  ArticulatedModel model = TrunkSegmentBodyModelStructure({"chest"});
  for (ModelJoint& joint : model.joints) {
    const int j = paper.model.FindJoint(joint.role);
    if (j >= 0) {
      joint = paper.model.joints[j];
      continue;
    }
    const int chest = paper.gt.skeleton.FindRole("chest");
    joint.position_in_reference_m =
        paper.gt.frames[paper.reference_frame].world_from_joint[chest].translation;
  }
  model.end_sites = paper.model.end_sites;
  for (ModelEndSite& site : model.end_sites) {
    if (site.role == "head") site.part_id = kFirstTrunkSegmentPartId;
  }
  model.torso_pivot_in_reference_m = paper.model.torso_pivot_in_reference_m;
  model.provenance = paper.model.provenance;
  const auto chest_motions = JointRoleMotions(paper.gt, "chest");
  EXPECT_TRUE(chest_motions.ok()) << chest_motions.message();
  const Rigid3d& m = (*chest_motions)[paper.reference_frame];
  model.provenance["reference_part_motions"].push_back(
      {{"part", kFirstTrunkSegmentPartId},
       {"q_wxyz", {m.rotation.w(), m.rotation.x(), m.rotation.y(), m.rotation.z()}},
       {"t_m", {m.translation.x(), m.translation.y(), m.translation.z()}}});
  EXPECT_TRUE(model.Validate().ok()) << model.Validate().message();
  scene.model = model;
  scene.track = TrackResultForModel(model, "model", "sequence");
  for (size_t f = 0; f < paper.track.frames.size(); ++f) {
    std::vector<double> state = paper.states[f];
    state.insert(state.begin() + 6, 3, 0.0);  // the chest block follows the torso's
    TrackFrameRecord record = paper.track.frames[f];
    SetState(model, state, &record);
    scene.states[f] = state;
    scene.track.frames.push_back(record);
  }
  return scene;
}

TEST(TrackEvaluationTest, TrunkSegmentTrackBuiltFromTheTruthScoresZero) {
  TrackScene scene = WithChestSegment(MakeTrackScene(6));
  const TrackEvaluation e = Evaluate(scene);
  ASSERT_EQ(e.rotations.size(), 10u);  // torso + chest + 8 joints
  EXPECT_EQ(e.rotations[1].role, "chest");
  for (const JointRotationError& r : e.rotations) EXPECT_LT(r.geodesic_stats.max, 1e-5) << r.role;
  ASSERT_EQ(e.dofs.size(), 25u);
  for (const DofSeries& d : e.dofs) EXPECT_LT(d.error_stats.max, 1e-5) << d.name;
  EXPECT_LT(e.mpjpe_stats.max, 1e-6);
  // The segment's ball joint has a bone (to the shoulders above it), and the floor
  // fits the 25 DOF exactly.
  EXPECT_LT(Rotation(e, "chest").swing_stats.max, 1e-5);
  EXPECT_EQ(Rotation(e, "chest").swing_stats.count, 6);
  ASSERT_TRUE(e.floor.has_value());
  EXPECT_EQ(e.floor->num_not_converged, 0);
  EXPECT_LT(e.floor->errors.mpjpe_stats.max, 1e-3);
  for (const JointRotationError& r : e.floor->errors.rotations) {
    EXPECT_LT(r.geodesic_stats.max, 1e-4) << r.role;
  }

  // Bending the segment 10 degrees at frame 3 is a 10 degree chest error there, and
  // the arms it carries (their joints relative to it are unchanged) move off.
  TrackFrameRecord& record = scene.track.frames[3];
  std::vector<double> state = record.state;
  state[6] = DegToRad(10);
  SetState(scene.model, state, &record);
  const TrackEvaluation bent = Evaluate(scene);
  EXPECT_NEAR(bent.rotations[1].geodesic_error_deg[3], 10.0, 1e-6);
  EXPECT_LT(bent.rotations[0].geodesic_error_deg[3], 1e-5);  // the torso did not move
  for (const JointRotationError& r : bent.rotations) {
    if (r.role != "chest") {
      EXPECT_LT(r.geodesic_stats.max, 1e-5) << r.role;
    }
  }
  EXPECT_GT(bent.mpjpe_mm[3], 1.0);
}

TEST(TrackEvaluationTest, TrunkSegmentNeedsItsRoleInTheTruth) {
  TrackScene scene = WithChestSegment(MakeTrackScene(4));
  scene.track.parts[1].name = "torso_spine";  // the scene's skeleton has no spine
  EXPECT_EQ(EvaluateTrack(scene.track, scene.gt, {}).message(),
            "track part 'torso_spine': ground truth skeleton: no joint with role 'spine'");
  scene.track.parts[1].name = "abdomen";
  EXPECT_NE(EvaluateTrack(scene.track, scene.gt, {})
                .message()
                .find("is not a body part of the ground truth"),
            std::string::npos);
}

TEST(TrackEvaluationTest, ShoulderStateRotatedTenDegrees) {
  TrackScene scene = MakeTrackScene(5);
  // R_b' = R(10 deg about u) R_b for the left shoulder at frame 3: the whole arm swings
  // about the shoulder centre; the elbow's relative rotation is unchanged.
  const int frame = 3;
  const Eigen::Vector3d u = Eigen::Vector3d(0.6, 0.0, 0.8);
  const Eigen::Quaterniond rw(Eigen::AngleAxisd(DegToRad(10.0), u));
  std::vector<double> state = scene.states[frame];
  const int offset = scene.model.DofLayout()[1].offset;  // left_shoulder
  const Eigen::Vector3d aa(state[offset], state[offset + 1], state[offset + 2]);
  const Eigen::Quaterniond r_b = QuaternionFromAngleAxis(aa);
  const Eigen::Vector3d aa_new = AngleAxisFromQuaternion(rw * r_b);
  for (int k = 0; k < 3; ++k) state[offset + k] = aa_new[k];
  SetState(scene.model, state, &scene.track.frames[frame]);

  const TrackEvaluation e = Evaluate(scene);
  EXPECT_NEAR(Rotation(e, "left_shoulder").geodesic_error_deg[frame], 10.0, 1e-7);
  EXPECT_NEAR(Rotation(e, "left_shoulder").geodesic_stats.max, 10.0, 1e-7);
  EXPECT_NEAR(Rotation(e, "left_shoulder").geodesic_stats.rms, 10.0 / std::sqrt(5.0), 1e-7);
  EXPECT_LT(Rotation(e, "left_elbow").geodesic_stats.max, 1e-5);
  EXPECT_LT(Rotation(e, "right_shoulder").geodesic_stats.max, 1e-5);
  EXPECT_LT(Rotation(e, "torso").geodesic_stats.max, 1e-5);
  // The elbow centre moves on a circle about the shoulder: |(Rw - I) R_b (Ye - Ys)|,
  // i.e. 2 sin(5 deg) times the part of R_b (Ye - Ys) perpendicular to u.
  const Eigen::Vector3d ys = scene.model.joints[0].position_in_reference_m;
  const Eigen::Vector3d ye = scene.model.joints[1].position_in_reference_m;
  const Eigen::Vector3d v = r_b * (ye - ys);
  const Eigen::Vector3d v_perp = v - v.dot(u) * u;
  EXPECT_NEAR(Position(e, "left_elbow").error_mm[frame],
              1000.0 * 2.0 * std::sin(DegToRad(5.0)) * v_perp.norm(), 1e-6);
  EXPECT_LT(Position(e, "left_shoulder").stats.max, 1e-6);
  EXPECT_GT(Position(e, "left_wrist").error_mm[frame], 1.0);
  EXPECT_LT(Position(e, "left_elbow").error_mm[frame - 1], 1e-6);
}

TEST(TrackEvaluationTest, BallErrorSplitsIntoSwingAndTwistAboutTheBone) {
  TrackScene scene = MakeTrackScene(4);
  // R_b' = R_b R(10 deg about v): about the bone (shoulder -> elbow) a pure twist
  // error, about a perpendicular axis a pure swing error of the bone direction.
  const Eigen::Vector3d bone = (scene.model.joints[1].position_in_reference_m -
                                scene.model.joints[0].position_in_reference_m)
                                   .normalized();
  const int offset = scene.model.DofLayout()[1].offset;  // left_shoulder
  const auto turn = [&](int frame, const Eigen::Vector3d& v) {
    std::vector<double> state = scene.states[frame];
    const Eigen::Quaterniond r_b = QuaternionFromAngleAxis(
        Eigen::Vector3d(state[offset], state[offset + 1], state[offset + 2]));
    const Eigen::Vector3d aa =
        AngleAxisFromQuaternion(r_b * Eigen::Quaterniond(Eigen::AngleAxisd(DegToRad(10.0), v)));
    for (int k = 0; k < 3; ++k) state[offset + k] = aa[k];
    SetState(scene.model, state, &scene.track.frames[frame]);
  };
  turn(1, bone);
  turn(2, bone.unitOrthogonal());
  const TrackEvaluation e = Evaluate(scene);
  const JointRotationError& shoulder = Rotation(e, "left_shoulder");
  EXPECT_NEAR(shoulder.twist_error_deg[1], 10.0, 1e-7);
  EXPECT_NEAR(shoulder.swing_error_deg[1], 0.0, 1e-7);
  EXPECT_NEAR(shoulder.twist_error_deg[2], 0.0, 1e-7);
  EXPECT_NEAR(shoulder.swing_error_deg[2], 10.0, 1e-7);
  EXPECT_NEAR(shoulder.representable_error_deg[2], 10.0, 1e-7);
  EXPECT_NEAR(shoulder.geodesic_error_deg[1], 10.0, 1e-7);
  EXPECT_NEAR(shoulder.swing_stats.max, 10.0, 1e-7);
  EXPECT_TRUE(shoulder.flexion_error_deg.empty());
  // A twist about the bone leaves the elbow where it was.
  EXPECT_LT(Position(e, "left_elbow").error_mm[1], 1e-6);
  EXPECT_GT(Position(e, "left_elbow").error_mm[2], 1.0);
  EXPECT_NEAR(e.joint_representable_stats.max, 10.0, 1e-7);
}

TEST(TrackEvaluationTest, UpperArmMotionRotatedTenDegrees) {
  TrackScene scene = MakeTrackScene(5);
  // Only the upper arm's motion turns by 10 deg (the lower arm stays): the shoulder is
  // 10 deg off, and so is the elbow, whose parent moved under it.
  const int frame = 1;
  TrackFrameRecord& record = scene.track.frames[frame];
  const int upper = scene.model.FindPart(static_cast<int>(BodyPart::kLeftUpperArm));
  const Eigen::Vector3d centre = record.joint_positions[0];  // left shoulder, world
  const Rigid3d turn = Rigid3d::FromTranslation(centre) *
                       Rigid3d::FromRotation(Eigen::Quaterniond(
                           Eigen::AngleAxisd(DegToRad(10.0), Eigen::Vector3d(0, 1, 0)))) *
                       Rigid3d::FromTranslation(-centre);
  record.part_motions[upper] = turn * record.part_motions[upper];
  const TrackEvaluation e = Evaluate(scene);
  EXPECT_NEAR(Rotation(e, "left_shoulder").geodesic_error_deg[frame], 10.0, 1e-7);
  EXPECT_NEAR(Rotation(e, "left_elbow").geodesic_error_deg[frame], 10.0, 1e-7);
  EXPECT_LT(Rotation(e, "right_elbow").geodesic_stats.max, 1e-5);
  EXPECT_LT(e.mpjpe_stats.max, 1e-6);  // positions were not touched
}

TEST(TrackEvaluationTest, HingeStateOffByTenDegreesHasSignedError) {
  TrackScene scene = MakeTrackScene(4);
  const int frame = 2;
  std::vector<double> state = scene.states[frame];
  const int knee = scene.model.FindJoint("right_knee");
  state[scene.model.DofLayout()[knee + 1].offset] += DegToRad(10.0);
  SetState(scene.model, state, &scene.track.frames[frame]);
  const TrackEvaluation e = Evaluate(scene);
  const DofSeries& dof = Dof(e, "right_knee_angle");
  EXPECT_EQ(dof.unit, "deg");
  EXPECT_NEAR(dof.error[frame], 10.0, 1e-7);
  EXPECT_NEAR(Rotation(e, "right_knee").geodesic_error_deg[frame], 10.0, 1e-7);
  EXPECT_NEAR(Rotation(e, "right_knee").flexion_error_deg[frame], 10.0, 1e-7);
  EXPECT_NEAR(Rotation(e, "right_knee").representable_error_deg[frame], 10.0, 1e-7);
  EXPECT_LT(Rotation(e, "right_knee").off_axis_error_stats.max, 1e-6);
  EXPECT_LT(Rotation(e, "right_knee").off_axis_truth_stats.max, 1e-6);
  EXPECT_TRUE(Rotation(e, "right_knee").swing_error_deg.empty());
  EXPECT_LT(Rotation(e, "right_hip").geodesic_stats.max, 1e-5);
  EXPECT_GT(Position(e, "right_ankle").error_mm[frame], 1.0);
  EXPECT_LT(Position(e, "right_knee").error_mm[frame], 1e-6);
}

TEST(TrackEvaluationTest, TorsoTranslationErrorAtThePivot) {
  TrackScene scene = MakeTrackScene(3);
  std::vector<double> state = scene.states[1];
  state[3] += 0.003;
  state[5] -= 0.004;  // 5 mm
  SetState(scene.model, state, &scene.track.frames[1]);
  const TrackEvaluation e = Evaluate(scene);
  EXPECT_NEAR(e.torso_pivot_error_mm[1], 5.0, 1e-7);
  EXPECT_NEAR(Dof(e, "torso_t_x").error[1], 3.0, 1e-7);
  EXPECT_NEAR(Dof(e, "torso_t_z").error[1], -4.0, 1e-7);
  EXPECT_LT(Rotation(e, "torso").geodesic_stats.max, 1e-5);
  // Every position moves with the torso by the same 5 mm; PA-MPJPE removes it.
  EXPECT_NEAR(e.mpjpe_mm[1], 5.0, 1e-6);
  EXPECT_LT(e.pa_mpjpe_mm[1], 1e-6);
}

TEST(TrackEvaluationTest, SimilarityTransformedPositionsHaveZeroPaMpjpe) {
  TrackScene scene = MakeTrackScene(3);
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  for (Eigen::Vector3d& x : scene.track.frames[2].joint_positions) {
    x = 1.2 * (r * x) + Eigen::Vector3d(0.3, -0.1, 0.5);
  }
  const TrackEvaluation e = Evaluate(scene);
  EXPECT_GT(e.mpjpe_mm[2], 100.0);
  EXPECT_LT(e.pa_mpjpe_mm[2], 1e-6);
  EXPECT_LT(e.mpjpe_mm[1], 1e-6);
  EXPECT_NEAR(e.mpjpe_stats.max, e.mpjpe_mm[2], 1e-9);
}

TEST(TrackEvaluationTest, LostIntervalsOfALimb) {
  TrackScene scene = MakeTrackScene(9);
  // Left elbow 40 deg off in frames 2, 3, 4 (3 frames: lost, recovered at 5); right
  // elbow 40 deg off in frames 6, 7 only (a glitch, not lost).
  const auto bend = [&](const char* role, int frame) {
    std::vector<double> state = scene.states[frame];
    state[scene.model.DofLayout()[scene.model.FindJoint(role) + 1].offset] += DegToRad(40.0);
    SetState(scene.model, state, &scene.track.frames[frame]);
  };
  for (int f : {2, 3, 4}) bend("left_elbow", f);
  for (int f : {6, 7}) bend("right_elbow", f);
  const TrackEvaluation e = Evaluate(scene);
  ASSERT_EQ(e.limbs.size(), 4u);
  const LimbLostResult& left = e.limbs[0];
  EXPECT_EQ(left.limb, "left_arm");
  EXPECT_EQ(left.roles, (std::vector<std::string>{"left_shoulder", "left_elbow", "left_wrist"}));
  ASSERT_EQ(left.intervals.size(), 1u);
  EXPECT_EQ(left.intervals[0].first_frame, 2);
  EXPECT_EQ(left.intervals[0].last_frame, 4);
  EXPECT_EQ(left.intervals[0].num_frames, 3);
  ASSERT_TRUE(left.intervals[0].recovery_frame.has_value());
  EXPECT_EQ(*left.intervals[0].recovery_frame, 5);
  EXPECT_EQ(left.num_lost_frames, 3);
  const LimbLostResult& right = e.limbs[1];
  EXPECT_EQ(right.limb, "right_arm");
  EXPECT_TRUE(right.intervals.empty());
  EXPECT_TRUE(right.over[6] && right.over[7] && !right.over[5]);
  // Looser rotation threshold: only the wrist's position error can flag the limb now.
  TrackEvaluationOptions options;
  options.lost_rotation_error_deg = 45.0;
  options.lost_position_error_mm = 1e6;
  EXPECT_TRUE(Evaluate(scene, options).limbs[0].intervals.empty());
  options.lost_min_frames = 2;
  options.lost_rotation_error_deg = 30.0;
  EXPECT_EQ(Evaluate(scene, options).limbs[1].intervals.size(), 1u);
}

TEST(TrackEvaluationTest, RequiresTheModelsReference) {
  TrackScene scene = MakeTrackScene(2);
  scene.track.model_provenance.erase("reference_part_motions");
  StatusOr<TrackEvaluation> e = EvaluateTrack(scene.track, scene.gt, {});
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.message().find("model_provenance.reference_part_motions: missing. Scoring needs a "
                             "model whose reference pose is known"),
            std::string::npos)
      << e.message();
  scene = MakeTrackScene(2);
  scene.track.model_provenance["reference_part_motions"][3]["q_wxyz"] = {2, 0, 0, 0};
  e = EvaluateTrack(scene.track, scene.gt, {});
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.message().find("reference_part_motions[3].q_wxyz: expected a unit quaternion"),
            std::string::npos)
      << e.message();
}

TEST(TrackEvaluationTest, RejectsFramesBeyondTheTruthAndBadOptions) {
  TrackScene scene = MakeTrackScene(3);
  scene.gt.frames.pop_back();
  StatusOr<TrackEvaluation> e = EvaluateTrack(scene.track, scene.gt, {});
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.message().find("tracked frame 2 is not a frame of the ground truth (2 frames)"),
            std::string::npos)
      << e.message();
  TrackEvaluationOptions options;
  options.lost_min_frames = 0;
  e = EvaluateTrack(MakeTrackScene(2).track, MakeTrackScene(2).gt, options);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.message().find("lost_min_frames: expected at least 1"), std::string::npos);
}

TEST(TrackEvaluationTest, UnmatchedRolesAreListed) {
  TrackScene scene = MakeTrackScene(2);
  // A skeleton without a head role: the head end site cannot be scored.
  Skeleton skeleton = scene.gt.skeleton;
  skeleton.mutable_joints()[skeleton.FindRole("head")].role = "";
  scene.gt.skeleton = skeleton;
  const TrackEvaluation e = Evaluate(scene);
  EXPECT_EQ(e.unmatched_roles, std::vector<std::string>{"head"});
  EXPECT_EQ(e.positions.size(), 13u);
}

TEST(TrackEvaluationTest, DirectoryLoaderErrors) {
  const std::string dir = std::string(SFSAT_TEST_TMP_DIR) + "/track_evaluation_test";
  fs::remove_all(dir);
  fs::create_directories(dir + "/sequence");
  StatusOr<TrackEvaluation> e = EvaluateTrackDirectory(dir + "/track", dir + "/sequence", {});
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.message().find(dir + "/track is not a complete track output"), std::string::npos)
      << e.message();
  TrackScene scene = MakeTrackScene(3);
  ASSERT_TRUE(WriteTrackResult(dir + "/track", scene.track).ok());
  e = EvaluateTrackDirectory(dir + "/track", dir + "/sequence", {});
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.message().find(dir + "/sequence/gt: missing: the sequence has no ground truth"),
            std::string::npos)
      << e.message();
  ASSERT_TRUE(WriteGroundTruthTables(dir + "/sequence/gt", scene.gt).ok());
  e = EvaluateTrackDirectory(dir + "/track", dir + "/sequence", {});
  ASSERT_TRUE(e.ok()) << e.message();
  EXPECT_LT(e->joint_geodesic_stats.max, 1e-5);
  EXPECT_LT(e->mpjpe_stats.max, 1e-6);
}

TEST(SwingTwistTest, TwistOfAHingeRotationAndOfASwing) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
  for (double angle : {-3.0, -1.0, 0.0, 0.4, 2.9}) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(angle, axis));
    EXPECT_NEAR(TwistAngleRad(q, axis), angle, 1e-12);
    EXPECT_NEAR(TwistAngleRad(Eigen::Quaterniond(-q.coeffs()), axis), angle, 1e-12);
    // A swing before it (about a perpendicular axis) leaves the twist alone.
    const Eigen::Vector3d perpendicular = axis.unitOrthogonal();
    const Eigen::Quaterniond swing(Eigen::AngleAxisd(0.8, perpendicular));
    EXPECT_NEAR(TwistAngleRad(swing * q, axis), angle, 1e-12);
    EXPECT_NEAR(TwistAngleRad(swing, axis), 0.0, 1e-12);
  }
  EXPECT_NEAR(WrapAngleRad(3 * kPi / 2), -kPi / 2, 1e-12);
}

TEST(SwingTwistTest, SwingAngleIsHowFarTheAxisTurns) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, 1, -0.7).normalized();
  const Eigen::Vector3d perpendicular = axis.unitOrthogonal();
  for (double swing : {0.0, 0.2, 1.5, 3.0}) {
    for (double twist : {-2.0, 0.0, 0.9}) {
      const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(swing, perpendicular)) *
                                   Eigen::Quaterniond(Eigen::AngleAxisd(twist, axis));
      EXPECT_NEAR(SwingAngleRad(q, axis), swing, 1e-12);
      EXPECT_NEAR(SwingAngleRad(Eigen::Quaterniond(-q.coeffs()), axis), swing, 1e-12);
    }
  }
  std::mt19937 rng(3);
  std::normal_distribution<double> n;
  for (int i = 0; i < 20; ++i) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
    const double turned = std::acos(std::clamp(axis.dot(q * axis), -1.0, 1.0));
    EXPECT_NEAR(SwingAngleRad(q, axis), turned, 1e-9);
  }
  EXPECT_NEAR(WrapAngleRad(-kPi), kPi, 1e-12);
}

}  // namespace
}  // namespace sfsat
