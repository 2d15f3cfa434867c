#include "metrics/track/representation_floor.h"

#include <gtest/gtest.h>

#include <random>

#include "core/geometry/swing_twist.h"
#include "metrics/track/track_evaluation.h"
#include "tests/testing/track_test_scene.h"

namespace sfsat {
namespace {

using testing::MakeTrackScene;
using testing::SetState;
using testing::TrackScene;

// Random states of the model: torso within 0.5 rad and 0.3 m, ball joints within
// 1.2 rad, hinges within 2 rad.
std::vector<std::vector<double>> RandomStates(const ArticulatedModel& model, int num_frames,
                                              unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<std::vector<double>> states;
  const std::vector<DofBlock> layout = model.DofLayout();
  for (int f = 0; f < num_frames; ++f) {
    std::vector<double> state(model.NumDof());
    for (int k = 0; k < 3; ++k) {
      state[k] = 0.3 * u(rng);
      state[3 + k] = 0.3 * u(rng);
    }
    for (size_t b = 1; b < layout.size(); ++b) {
      const double range = layout[b].size == 1 ? 2.0 : 0.7;
      for (int k = 0; k < layout[b].size; ++k) state[layout[b].offset + k] = range * u(rng);
    }
    states.push_back(state);
  }
  return states;
}

// A scene whose truth is the model itself: the model's reference pose is the
// avatar's rest pose (D_p(ref) = identity), the true part motions are the model's
// part motions at `states`, and the true positions of the position roles are the
// model's. The left forearm's true motion is also turned by `forearm_twist_rad`
// about its own bone (the line from the elbow to the wrist), which moves no
// position role. The track holds the untwisted states.
TrackScene ModelTruthScene(const std::vector<std::vector<double>>& states,
                           double forearm_twist_rad) {
  TrackScene scene = MakeTrackScene(2);
  ArticulatedModel& model = scene.model;
  // The left elbow's hinge axis perpendicular to the forearm, so that a twist about
  // the forearm is all off-axis.
  const int elbow = model.FindJoint("left_elbow");
  const Eigen::Vector3d elbow_position = model.joints[elbow].position_in_reference_m;
  Eigen::Vector3d wrist_position = Eigen::Vector3d::Zero();
  for (const ModelEndSite& site : model.end_sites) {
    if (site.role == "left_wrist") wrist_position = site.position_in_reference_m;
  }
  const Eigen::Vector3d bone = (wrist_position - elbow_position).normalized();
  Eigen::Vector3d& axis = model.joints[elbow].hinge_axis_in_reference;
  axis = (axis - axis.dot(bone) * bone).normalized();
  nlohmann::json identity = nlohmann::json::array();
  for (int p = 1; p <= kNumBodyParts; ++p) {
    identity.push_back({{"part", p}, {"q_wxyz", {1, 0, 0, 0}}, {"t_m", {0, 0, 0}}});
  }
  model.provenance["reference_part_motions"] = identity;
  const Rigid3d twist =
      Rigid3d::FromTranslation(elbow_position) *
      Rigid3d::FromRotation(Eigen::Quaterniond(Eigen::AngleAxisd(forearm_twist_rad, bone))) *
      Rigid3d::FromTranslation(-elbow_position);

  scene.track = TrackResultForModel(model, "model", "sequence");
  scene.states = states;
  const std::vector<std::string> roles = scene.track.PositionRoles();
  GroundTruthFrame frame0 = scene.gt.frames[0];
  scene.gt.frames.clear();
  for (size_t f = 0; f < states.size(); ++f) {
    TrackFrameRecord record;
    record.frame = static_cast<int>(f);
    SetState(model, states[f], &record);
    GroundTruthFrame g = frame0;
    for (int p = 0; p < kNumBodyParts; ++p) {
      g.part_motion[model.parts[p].id - 1] = record.part_motions[p];
    }
    Rigid3d& forearm = g.part_motion[static_cast<int>(BodyPart::kLeftLowerArm) - 1];
    forearm = forearm * twist;
    for (size_t k = 0; k < roles.size(); ++k) {
      g.world_from_joint[scene.gt.skeleton.FindRole(roles[k])].translation =
          record.joint_positions[k];
    }
    scene.gt.frames.push_back(g);
    scene.track.frames.push_back(record);
  }
  return scene;
}

TrackEvaluation Evaluate(const TrackScene& scene, const TrackEvaluationOptions& options = {}) {
  StatusOr<TrackEvaluation> e = EvaluateTrack(scene.track, scene.gt, options);
  EXPECT_TRUE(e.ok()) << e.message();
  return e.ok() ? *e : TrackEvaluation();
}

const JointRotationError& Rotation(const MotionErrors& e, const std::string& role) {
  for (const JointRotationError& r : e.rotations) {
    if (r.role == role) return r;
  }
  ADD_FAILURE() << "no rotation " << role;
  return e.rotations[0];
}

TEST(RepresentationFloorTest, ProjectionOfTheModelsOwnMotionIsItsState) {
  const TrackScene scene = MakeTrackScene(5);
  const KinematicChain chain = *KinematicChain::FromModel(scene.model);
  for (const std::vector<double>& state : RandomStates(scene.model, 5, 3)) {
    const std::vector<Rigid3d> motions = PartTransformsRigid3d(chain, state);
    const std::vector<Rigid3d> projected =
        PartTransformsRigid3d(chain, ProjectMotionsOntoState(scene.model, motions));
    for (size_t p = 0; p < motions.size(); ++p) {
      EXPECT_LT(GeodesicAngleRad(motions[p].rotation, projected[p].rotation), 1e-9) << p;
      EXPECT_LT((motions[p].translation - projected[p].translation).norm(), 1e-9) << p;
    }
  }
}

TEST(RepresentationFloorTest, FitFromAPerturbedStartReachesTheModelsOwnPositions) {
  const TrackScene scene = MakeTrackScene(2);
  const KinematicChain chain = *KinematicChain::FromModel(scene.model);
  const std::vector<PositionRolePoint> points = PositionRolePoints(scene.model);
  ASSERT_EQ(points.size(), 14u);  // 8 joints + 6 end sites
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> noise(-0.15, 0.15);
  for (const std::vector<double>& state : RandomStates(scene.model, 6, 7)) {
    const std::vector<Rigid3d> motions = PartTransformsRigid3d(chain, state);
    std::vector<PositionTarget> targets;
    for (const PositionRolePoint& point : points) {
      targets.push_back({point.part, point.point_in_reference_m,
                         motions[point.part] * point.point_in_reference_m});
    }
    std::vector<double> start = state;
    for (double& v : start) v += noise(rng);
    const FloorFit fit = FitStateToPositions(chain, targets, start, {});
    EXPECT_TRUE(fit.converged);
    EXPECT_LT(fit.rms_residual_m, 1e-9);
    const std::vector<Rigid3d> fitted = PartTransformsRigid3d(chain, fit.state);
    for (const PositionTarget& target : targets) {
      EXPECT_LT(
          (fitted[target.part] * target.point_in_reference_m - target.target_in_world_m).norm(),
          1e-6);
    }
  }
}

TEST(RepresentationFloorTest, FloorIsExactOnAMotionTheModelRepresents) {
  TrackScene scene = MakeTrackScene(2);
  scene = ModelTruthScene(RandomStates(scene.model, 8, 13), 0.0);
  // The tracker is off (5 degrees on a shoulder); the floor does not depend on it.
  std::vector<double> state = scene.states[4];
  state[6] += DegToRad(5.0);
  SetState(scene.model, state, &scene.track.frames[4]);
  const TrackEvaluation e = Evaluate(scene);
  ASSERT_TRUE(e.floor.has_value());
  const RepresentationFloorResult& floor = *e.floor;
  EXPECT_EQ(floor.num_not_converged, 0);
  EXPECT_LT(floor.errors.mpjpe_stats.max, 1e-3);  // mm: 1e-6 m
  EXPECT_LT(floor.errors.torso_pivot_stats.max, 1e-3);
  for (const JointRotationError& r : floor.errors.rotations) {
    EXPECT_LT(r.geodesic_stats.max, 1e-4) << r.role;
    EXPECT_LT(r.representable_stats.max, 1e-4) << r.role;
    EXPECT_LT(r.flexion_stats.max, 1e-4) << r.role;
    EXPECT_LT(r.swing_stats.max, 1e-4) << r.role;
    EXPECT_LT(r.twist_stats.max, 1e-4) << r.role;
  }
  ASSERT_EQ(floor.fit_ms.size(), 8u);
  EXPECT_GT(floor.median_fit_ms, 0.0);
  EXPECT_GT(Rotation(e, "left_shoulder").geodesic_error_deg[4], 1.0);  // the tracker's error
}

TEST(RepresentationFloorTest, ForearmTwistIsTheFloorsOffAxisResidual) {
  const double twist_deg = 40.0;
  TrackScene scene = MakeTrackScene(2);
  scene = ModelTruthScene(RandomStates(scene.model, 6, 17), DegToRad(twist_deg));
  const TrackEvaluation e = Evaluate(scene);
  ASSERT_TRUE(e.floor.has_value());
  const MotionErrors& floor = e.floor->errors;
  // The twist moves no position: the floor fits exactly and keeps the untwisted
  // state, whose left elbow is the twist off in rotation, all of it off-axis.
  EXPECT_LT(floor.mpjpe_stats.max, 1e-3);
  for (const MotionErrors* errors : {static_cast<const MotionErrors*>(&e), &floor}) {
    const JointRotationError& elbow = Rotation(*errors, "left_elbow");
    ASSERT_EQ(elbow.off_axis_error_deg.size(), 6u);
    for (size_t i = 0; i < 6; ++i) {
      EXPECT_NEAR(elbow.geodesic_error_deg[i], twist_deg, 1e-4) << i;
      EXPECT_NEAR(elbow.off_axis_truth_deg[i], twist_deg, 1e-6) << i;
      EXPECT_NEAR(elbow.off_axis_error_deg[i], twist_deg, 1e-4) << i;
      EXPECT_NEAR(elbow.flexion_error_deg[i], 0.0, 1e-4) << i;
    }
    EXPECT_LT(Rotation(*errors, "left_shoulder").geodesic_stats.max, 1e-4);
    EXPECT_LT(Rotation(*errors, "right_elbow").off_axis_truth_stats.max, 1e-6);
  }
  EXPECT_NEAR(Rotation(floor, "left_elbow").off_axis_error_stats.rms, twist_deg, 1e-4);

  // The representable rule forgives the twist; the geodesic rule calls the arm lost.
  ASSERT_EQ(e.limbs[0].limb, "left_arm");
  EXPECT_EQ(e.limbs[0].num_lost_frames, 0);
  EXPECT_EQ(floor.limbs[0].num_lost_frames, 0);
  TrackEvaluationOptions geodesic;
  geodesic.lost_rotation_rule = LostRotationRule::kGeodesic;
  geodesic.representation_floor = false;
  const TrackEvaluation g = Evaluate(scene, geodesic);
  EXPECT_FALSE(g.floor.has_value());
  EXPECT_EQ(g.limbs[0].num_lost_frames, 6);
  EXPECT_EQ(g.limbs[1].num_lost_frames, 0);
}

TEST(RepresentationFloorTest, OptionsAndRuleNames) {
  RepresentationFloorOptions options;
  EXPECT_TRUE(options.Check().ok());
  options.max_iterations = 0;
  EXPECT_EQ(options.Check().message(), "floor.max_iterations: expected at least 1");
  TrackEvaluationOptions evaluation;
  evaluation.floor.parameter_tolerance = -1;
  EXPECT_EQ(evaluation.Check().message(), "floor.parameter_tolerance: expected a positive number");
  EXPECT_EQ(*ParseLostRotationRule("geodesic"), LostRotationRule::kGeodesic);
  EXPECT_EQ(*ParseLostRotationRule("representable"), LostRotationRule::kRepresentable);
  EXPECT_EQ(ParseLostRotationRule("swing").message(),
            "lost rotation rule 'swing': expected 'representable' (hinge flexion, ball swing) or "
            "'geodesic'");
}

}  // namespace
}  // namespace sfsat
