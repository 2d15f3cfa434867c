// Registration of an exercise into the model's reference frame on a rendered limb
// pair with a known answer: a body box and a horizontal limb box on a vertical
// pivot at the body's side. The exercise's frame 0 holds the limb turned by 8
// degrees about the pivot; the model's reference frame holds it straight, with
// the whole object moved by a known rigid motion G. The body registration must
// find G, the straight-limb rotation about the pivot must find -8 degrees, and
// the distal joint must land where it lies on the straight limb. The images are
// ray cast with the texture moving with each part. The limb's points are exact
// surface samples (the thin limb keeps few CSPs), aligned by silhouettes alone
// (the samples' texture colors are not the prepared images' colors); the body's
// are the frame's CSPs, aligned by silhouettes and colors.
#include "tracker/model/exercise_registration.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <utility>
#include <vector>

#include "tests/testing/sfs_test_scene.h"
#include "tracker/align/rigid_alignment.h"
#include "tracker/model/rigid_frame.h"

namespace sfsat {
namespace {

constexpr double kDeg = M_PI / 180.0;
const Eigen::Vector3d kPivot(0.1, 0.0, 1.15);
constexpr double kLimbLength = 0.36;
// The exercise holds the limb turned by this much from the straight pose.
constexpr double kTurnDeg = 8.0;

// The straight limb: a horizontal box from the pivot along +X.
testing::Scene StraightLimb() {
  return testing::Scene{{},
                        {{kPivot + Eigen::Vector3d(0.5 * kLimbLength, 0, 0),
                          Eigen::Vector3d(0.5 * kLimbLength, 0.05, 0.05), 0}}};
}
testing::Scene Body() {
  return testing::Scene{{}, {{Eigen::Vector3d(0.0, 0.0, 1.0), Eigen::Vector3d(0.1, 0.09, 0.3), 0}}};
}

// The limb turned by yaw_deg about the vertical axis through the pivot.
Rigid3d LimbTurn(double yaw_deg) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw_deg * kDeg, Eigen::Vector3d::UnitZ()));
  return Rigid3d(q, kPivot - q * kPivot);
}

// The parts rendered (tests/testing/sfs_test_scene.h RenderParts) and prepared.
RigidFrame Prepare(const std::vector<std::pair<testing::Scene, Rigid3d>>& parts,
                   const CameraRig& rig) {
  const testing::RenderedFrame rendered = testing::RenderParts(parts, rig);
  RigidFrameOptions options;
  options.sfs.hull.voxel_size_m = 0.005;
  options.sfs.edges.boundary_step_px = 1;
  options.max_points = 0;
  StatusOr<RigidFrame> prepared =
      PrepareRigidFrame(0, rig, rendered.images, rendered.masks, options);
  EXPECT_TRUE(prepared.ok()) << prepared.message();
  return std::move(*prepared);
}

double AngleDeg(const Eigen::Quaterniond& q) {
  return Eigen::AngleAxisd(q.normalized()).angle() / kDeg;
}

// Exact colored surface points of a part's scene moved by its motion (the CSPs a
// perfect extraction would give).
std::vector<ColoredSurfacePoint> SurfacePoints(const testing::Scene& scene, const Rigid3d& motion,
                                               int count) {
  std::vector<ColoredSurfacePoint> points;
  for (const Eigen::Vector3d& s : scene.SurfaceSamples(count)) {
    ColoredSurfacePoint p;
    p.position_in_world = motion * s;
    p.color_rgb = testing::Scene::Texture(s);
    points.push_back(p);
  }
  return points;
}

struct LimbPairFrames {
  Rigid3d model_from_exercise;
  RigidFrame exercise, model;
};

LimbPairFrames RenderLimbPair() {
  const CameraRig rig = testing::TestRing(320, 240, 30.0);
  LimbPairFrames f;
  f.model_from_exercise =
      Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(4 * kDeg, Eigen::Vector3d::UnitZ())),
              Eigen::Vector3d(0.015, -0.01, 0.005));
  f.exercise = Prepare({{Body(), Rigid3d()}, {StraightLimb(), LimbTurn(kTurnDeg)}}, rig);
  f.model =
      Prepare({{Body(), f.model_from_exercise}, {StraightLimb(), f.model_from_exercise}}, rig);
  return f;
}

TEST(AlignRigidAboutPoint, FindsTheLimbTurnAboutAFixedPivot) {
  const LimbPairFrames f = RenderLimbPair();
  std::vector<ColoredSurfacePoint> limb_points =
      SurfacePoints(StraightLimb(), LimbTurn(kTurnDeg), 600);
  RigidAlignmentFrame limb = f.exercise.AlignmentFrame();
  limb.csps = &limb_points;
  RigidAlignmentOptions options;
  options.use_backward = false;
  options.use_color = false;  // exact points: the silhouettes alone pin the turn down
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  StatusOr<RigidAlignmentSummary> summary = AlignRigidAboutPoint(
      limb, f.model.AlignmentFrame(), options, f.model_from_exercise, kPivot, &rotation);
  ASSERT_TRUE(summary.ok()) << summary.message();
  const Eigen::Quaterniond truth(Eigen::AngleAxisd(-kTurnDeg * kDeg, Eigen::Vector3d::UnitZ()));
  EXPECT_LT(AngleDeg(rotation * truth.conjugate()), 0.5)
      << AngleDeg(rotation) << " deg about " << Eigen::AngleAxisd(rotation).axis().transpose()
      << ", " << limb_points.size() << " points, cost " << summary->initial_cost << " -> "
      << summary->final_cost << " its " << summary->num_lm_iterations;
}

TEST(AlignRigidAboutPoint, RefusesANonFinitePivot) {
  const LimbPairFrames f = RenderLimbPair();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  StatusOr<RigidAlignmentSummary> summary = AlignRigidAboutPoint(
      f.exercise.AlignmentFrame(), f.model.AlignmentFrame(), RigidAlignmentOptions(), Rigid3d(),
      Eigen::Vector3d(NAN, 0, 0), &rotation);
  ASSERT_FALSE(summary.ok());
  EXPECT_NE(summary.message().find("pivot is not finite"), std::string::npos) << summary.message();
}

TEST(RegisterExercise, CarriesTheDistalJointOntoTheStraightLimb) {
  const LimbPairFrames f = RenderLimbPair();
  // The exercise's one-joint result as the modeling stage gives it: its frame-0
  // points, the distal half of the limb moving, the joint halfway along the limb.
  const Eigen::Vector3d distal_in_exercise =
      kPivot + Eigen::AngleAxisd(kTurnDeg * kDeg, Eigen::Vector3d::UnitZ()) *
                   Eigen::Vector3d(0.5 * kLimbLength, 0, 0);
  // The still body: the exercise frame's CSPs off the limb (their colors are the
  // images', which the color term compares); the limb: exact samples, aligned by
  // silhouettes alone.
  OneJointResult joint;
  const testing::Scene limb_scene = StraightLimb();
  for (const ColoredSurfacePoint& p : f.exercise.points) {
    if (limb_scene.Sdf(LimbTurn(kTurnDeg).Inverse() * p.position_in_world) > 0.01) {
      joint.reference_points.push_back(p);
    }
  }
  joint.moving.assign(joint.reference_points.size(), 0);
  const Eigen::Vector3d along =
      Eigen::AngleAxisd(kTurnDeg * kDeg, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d::UnitX();
  for (const ColoredSurfacePoint& p : SurfacePoints(StraightLimb(), LimbTurn(kTurnDeg), 600)) {
    // Points of the limb inside the body's box are hidden; leave them out.
    if (Body().Sdf(p.position_in_world) < 0.002) continue;
    joint.reference_points.push_back(p);
    joint.moving.push_back((p.position_in_world - distal_in_exercise).dot(along) > 0);
  }
  joint.joint.kind = JointKind::kHinge;
  joint.joint.centre_m = distal_in_exercise;
  joint.joint.axis = Eigen::Vector3d::UnitZ();
  ExerciseRegistrationOptions options;
  options.limb_alignment.use_color = false;
  const Eigen::Vector3d pivot_in_model = f.model_from_exercise * kPivot;
  StatusOr<ExerciseRegistration> r =
      RegisterExercise(f.model, f.exercise, joint, pivot_in_model, options);
  ASSERT_TRUE(r.ok()) << r.message();
  const Rigid3d body_error = r->reference_from_exercise * f.model_from_exercise.Inverse();
  EXPECT_LT(AngleDeg(body_error.rotation), 0.3);
  EXPECT_LT(body_error.translation.norm(), 0.003);
  EXPECT_TRUE(r->limb_rotated);
  EXPECT_NEAR(r->limb_rotation_deg, kTurnDeg, 0.5);
  const Eigen::Vector3d truth =
      f.model_from_exercise * (kPivot + Eigen::Vector3d(0.5 * kLimbLength, 0, 0));
  EXPECT_LT((r->centre_m - truth).norm(), 0.004) << r->centre_m.transpose();
  EXPECT_LT(std::acos(std::min(1.0, std::abs(r->axis.z()))) / kDeg, 1.0);
}

TEST(RegisterExercise, RefusesAnExerciseWithTooFewBodyPoints) {
  const LimbPairFrames f = RenderLimbPair();
  OneJointResult joint;
  joint.reference_points = SurfacePoints(Body(), Rigid3d(), 1200);
  joint.moving.assign(joint.reference_points.size(), 1);  // nothing stays still
  StatusOr<ExerciseRegistration> r =
      RegisterExercise(f.model, f.exercise, joint, std::nullopt, ExerciseRegistrationOptions());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("points of the still body, fewer than"), std::string::npos)
      << r.message();
}

}  // namespace
}  // namespace sfsat
