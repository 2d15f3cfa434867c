#include "metrics/report/track_metrics_json.h"

#include <gtest/gtest.h>

#include "tests/testing/track_test_scene.h"

namespace sfsat {
namespace {

TEST(TrackMetricsJsonTest, KeysCarryUnitsAndLostIntervalsSerialise) {
  testing::TrackScene scene = testing::MakeTrackScene(6);
  // Left elbow 40 deg off from frame 3 to the end: lost, never recovered.
  for (int f = 3; f < 6; ++f) {
    std::vector<double> state = scene.states[f];
    state[scene.model.DofLayout()[scene.model.FindJoint("left_elbow") + 1].offset] += 0.7;
    testing::SetState(scene.model, state, &scene.track.frames[f]);
  }
  const StatusOr<TrackEvaluation> e = EvaluateTrack(scene.track, scene.gt, {});
  ASSERT_TRUE(e.ok()) << e.message();
  const nlohmann::json j = TrackEvaluationToJson(*e);
  for (const char* key :
       {"joint_geodesic_rms_deg", "joint_geodesic_max_deg", "torso_geodesic_rms_deg",
        "torso_pivot_error_mean_mm", "mpjpe_mean_mm", "mpjpe_median_mm", "mpjpe_max_mm",
        "pa_mpjpe_mean_mm", "num_lost_intervals", "num_lost_frames"}) {
    EXPECT_TRUE(j["summary"].contains(key)) << key;
  }
  EXPECT_EQ(j["summary"]["num_lost_intervals"], 1);
  EXPECT_EQ(j["summary"]["num_lost_frames"], 3);
  EXPECT_NEAR(j["rotation"]["left_elbow"]["geodesic_max_deg"].get<double>(), 0.7 * 180 / kPi, 1e-6);
  EXPECT_EQ(j["rotation"]["left_elbow"]["geodesic_deg"].size(), 6u);
  EXPECT_EQ(j["rotation"]["torso"]["type"], "torso");
  EXPECT_TRUE(j["dof"]["left_elbow_angle"].contains("error_rms_deg"));
  EXPECT_TRUE(j["dof"]["torso_t_x"].contains("error_max_mm"));
  EXPECT_TRUE(j["position"]["left_wrist"].contains("error_mean_mm"));
  const nlohmann::json& interval = j["lost"]["left_arm"]["intervals"][0];
  EXPECT_EQ(interval["first_frame"], 3);
  EXPECT_EQ(interval["last_frame"], 5);
  EXPECT_TRUE(interval["recovery_frame"].is_null());
  EXPECT_EQ(j["timing"]["num_frames"], 6);
  EXPECT_TRUE(j["timing"].contains("median_total_ms"));
  EXPECT_EQ(j["options"]["lost_min_frames"], 3);
  EXPECT_EQ(j["options"]["lost_rotation_rule"], "representable");
  EXPECT_EQ(j["options"]["representation_floor"], true);
  EXPECT_EQ(j["frames"].size(), 6u);
  // The split rotation errors: flexion and off-axis for a hinge, swing and twist
  // for a ball joint.
  const nlohmann::json& elbow = j["rotation"]["left_elbow"];
  EXPECT_NEAR(elbow["flexion_error_max_deg"].get<double>(), 0.7 * 180 / kPi, 1e-6);
  EXPECT_EQ(elbow["flexion_error_deg"].size(), 6u);
  EXPECT_LT(elbow["off_axis_truth_max_deg"].get<double>(), 1e-6);
  EXPECT_TRUE(elbow.contains("off_axis_error_rms_deg"));
  EXPECT_FALSE(elbow.contains("swing_error_rms_deg"));
  const nlohmann::json& shoulder = j["rotation"]["left_shoulder"];
  for (const char* key : {"swing_error_rms_deg", "swing_error_max_deg", "twist_error_rms_deg",
                          "twist_error_max_deg", "representable_rms_deg"}) {
    EXPECT_TRUE(shoulder.contains(key)) << key;
  }
  EXPECT_NEAR(j["summary"]["joint_representable_max_deg"].get<double>(), 0.7 * 180 / kPi, 1e-6);
  // The floor: its own summary, rotations and lost limbs, and what the fit cost.
  const nlohmann::json& floor = j["floor"];
  EXPECT_LT(floor["summary"]["mpjpe_max_mm"].get<double>(), 1e-3);
  EXPECT_LT(floor["rotation"]["left_elbow"]["flexion_error_max_deg"].get<double>(), 1e-4);
  EXPECT_EQ(floor["summary"]["num_lost_frames"], 0);
  for (const char* key : {"median_ms", "max_ms", "total_s", "median_iterations",
                          "num_not_converged", "rms_residual_max_mm"}) {
    EXPECT_TRUE(floor["fit"].contains(key)) << key;
  }
  TrackEvaluationOptions no_floor;
  no_floor.representation_floor = false;
  no_floor.lost_rotation_rule = LostRotationRule::kGeodesic;
  const nlohmann::json without =
      TrackEvaluationToJson(*EvaluateTrack(scene.track, scene.gt, no_floor));
  EXPECT_TRUE(without["floor"].is_null());
  EXPECT_EQ(without["options"]["lost_rotation_rule"], "geodesic");
  EXPECT_EQ(without["summary"]["num_lost_frames"], 3);

  const std::string table = FormatMetricTable("t", TrackEvaluationRows(*e));
  EXPECT_NE(table.find("left_arm lost frames"), std::string::npos) << table;
  EXPECT_NE(table.find("[3-5] -> never"), std::string::npos) << table;
  EXPECT_NE(table.find("MPJPE mean / median / max"), std::string::npos) << table;
  EXPECT_NE(table.find("representable rotation RMS / max"), std::string::npos) << table;
  EXPECT_NE(table.find("    flexion"), std::string::npos) << table;
  EXPECT_NE(table.find("    off-axis of the truth"), std::string::npos) << table;
  EXPECT_NE(table.find("    swing"), std::string::npos) << table;
  EXPECT_NE(table.find("lost-limb rule"), std::string::npos) << table;
  EXPECT_NE(table.find("floor fit per frame median / max"), std::string::npos) << table;
  EXPECT_NE(table.find("; floor 0.0 / 0.0 / 0.0)"), std::string::npos) << table;
}

}  // namespace
}  // namespace sfsat
