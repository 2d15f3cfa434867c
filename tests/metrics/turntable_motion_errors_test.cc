#include "metrics/shape/turntable_motion_errors.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/geometry/rotation.h"

namespace sfsat {
namespace {

Rigid3d Yaw(double deg, const Eigen::Vector3d& t = Eigen::Vector3d::Zero()) {
  return Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(DegToRad(deg), Eigen::Vector3d::UnitZ())), t);
}

// Known errors: a rotation error of 1 degree about the centre (in reference
// coordinates) moves nothing there; a translation error of 3 mm is 3 mm; RMS
// and max over the frames.
TEST(ComputeMotionErrors, KnownErrors) {
  const Eigen::Vector3d centre(0.5, 0.2, 1.0);
  const Rigid3d about_centre =
      Rigid3d::FromTranslation(centre) * Yaw(1.0) * Rigid3d::FromTranslation(-centre);
  const std::vector<Rigid3d> truth = {Rigid3d(), Yaw(30), Yaw(60)};
  const std::vector<Rigid3d> estimate = {
      Rigid3d(), truth[1] * about_centre,
      Rigid3d::FromTranslation(Eigen::Vector3d(0, 0.003, 0)) * truth[2]};
  auto e = ComputeMotionErrors({0, 5, 10}, estimate, truth, centre);
  ASSERT_TRUE(e.ok()) << e.message();
  ASSERT_EQ(e->frames.size(), 3u);
  EXPECT_EQ(e->frames[1].frame, 5);
  EXPECT_NEAR(e->frames[1].rotation_error_deg, 1.0, 1e-9);
  EXPECT_NEAR(e->frames[1].translation_error_mm, 0.0, 1e-9);
  EXPECT_NEAR(e->frames[2].rotation_error_deg, 0.0, 1e-9);
  EXPECT_NEAR(e->frames[2].translation_error_mm, 3.0, 1e-9);
  EXPECT_NEAR(e->rotation_rms_deg, std::sqrt(1.0 / 3.0), 1e-9);
  EXPECT_NEAR(e->translation_max_mm, 3.0, 1e-9);
  EXPECT_NEAR(e->rotation_max_deg, 1.0, 1e-9);
}

TEST(ComputeMotionErrors, CountsMustAgree) {
  EXPECT_NE(ComputeMotionErrors({0, 1}, {Rigid3d()}, {Rigid3d(), Rigid3d()}, {0, 0, 0})
                .message()
                .find("2 frames, 1 estimates, 2 truths"),
            std::string::npos);
}

}  // namespace
}  // namespace sfsat
