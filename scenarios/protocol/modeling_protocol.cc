#include "scenarios/protocol/modeling_protocol.h"

#include <cmath>
#include <random>

#include "core/geometry/rotation.h"

namespace sfsat {
namespace {

struct ExerciseKey {
  double phase;             // 0..1 over the sequence
  Eigen::Vector3d xyz_deg;  // intrinsic XYZ Euler of the moving joint
};

// Uniform [0, 1) from the raw generator output (portable across standard libraries).
double Uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// The keyframes of one exercise for the left side; `mirror` is applied for the right
// side by negating the y (abduction) and z (roll) angles.
std::vector<ExerciseKey> ExerciseKeys(const std::string& joint, double scale) {
  const auto v = [scale](double x, double y, double z) -> Eigen::Vector3d {
    return Eigen::Vector3d(x, y, z) * scale;
  };
  if (joint == "shoulder") {
    // Forward, sideways, back, then a circle in swing space centred on (15, 30)
    // with radius 25: the straight arm sweeps a cone.
    return {{0.00, v(0, 0, 0)},   {0.14, v(90, 0, 0)},   {0.28, v(0, 0, 0)}, {0.42, v(0, 70, 0)},
            {0.54, v(0, 0, 0)},   {0.63, v(-40, 0, 0)},  {0.72, v(0, 0, 0)}, {0.79, v(40, 30, 0)},
            {0.86, v(15, 55, 0)}, {0.93, v(-10, 30, 0)}, {1.00, v(0, 0, 0)}};
  }
  if (joint == "elbow") {
    return {{0.00, v(0, 0, 0)},
            {0.25, v(125, 0, 0)},
            {0.50, v(0, 0, 0)},
            {0.75, v(125, 0, 0)},
            {1.00, v(0, 0, 0)}};
  }
  if (joint == "hip") {
    return {{0.00, v(0, 0, 0)}, {0.16, v(60, 0, 0)}, {0.33, v(0, 0, 0)}, {0.48, v(-30, 0, 0)},
            {0.62, v(0, 0, 0)}, {0.80, v(0, 40, 0)}, {1.00, v(0, 0, 0)}};
  }
  if (joint == "waist") {
    // The upper body about the spine joint: bend forward, sideways to either side,
    // back a little, then a twist either way about the spine (legs still).
    return {{0.00, v(0, 0, 0)},   {0.14, v(35, 0, 0)},  {0.28, v(0, 0, 0)},   {0.40, v(0, 25, 0)},
            {0.52, v(0, -25, 0)}, {0.62, v(0, 0, 0)},   {0.70, v(-15, 0, 0)}, {0.78, v(0, 0, 0)},
            {0.87, v(0, 0, 35)},  {0.95, v(0, 0, -35)}, {1.00, v(0, 0, 0)}};
  }
  // knee
  return {{0.00, v(0, 0, 0)},
          {0.25, v(-110, 0, 0)},
          {0.50, v(0, 0, 0)},
          {0.75, v(-110, 0, 0)},
          {1.00, v(0, 0, 0)}};
}

// The exercise's side ("" for the waist), joint and the role that moves.
bool SplitExercise(const std::string& exercise, std::string* side, std::string* joint,
                   std::string* role) {
  if (exercise == "calib_waist") {
    *side = "";
    *joint = "waist";
    *role = "spine";
    return true;
  }
  for (const char* s : {"left", "right"}) {
    for (const char* j : {"shoulder", "elbow", "hip", "knee"}) {
      if (exercise == std::string("calib_") + s + "_" + j) {
        *side = s;
        *joint = j;
        *role = std::string(s) + "_" + j;
        return true;
      }
    }
  }
  return false;
}

// Constant rotations of the protocol's reference pose (extra limb abduction).
std::map<std::string, Eigen::Quaterniond> ReferenceRotations(const ProtocolMotionSpec& spec) {
  std::map<std::string, Eigen::Quaterniond> r;
  if (spec.arm_abduction_deg != 0.0) {
    r["left_shoulder"] = RotationFromEulerXyzDeg({0, spec.arm_abduction_deg, 0});
    r["right_shoulder"] = RotationFromEulerXyzDeg({0, -spec.arm_abduction_deg, 0});
  }
  if (spec.leg_abduction_deg != 0.0) {
    r["left_hip"] = RotationFromEulerXyzDeg({0, spec.leg_abduction_deg, 0});
    r["right_hip"] = RotationFromEulerXyzDeg({0, -spec.leg_abduction_deg, 0});
  }
  return r;
}

}  // namespace

const std::vector<std::string>& ProtocolExercises() {
  static const std::vector<std::string> kExercises = {"calib_left_shoulder", "calib_right_shoulder",
                                                      "calib_left_elbow",    "calib_right_elbow",
                                                      "calib_left_hip",      "calib_right_hip",
                                                      "calib_left_knee",     "calib_right_knee",
                                                      "calib_waist",         "turntable"};
  return kExercises;
}

Status ProtocolMotionSpec::Check() const {
  bool known = false;
  for (const std::string& e : ProtocolExercises()) known = known || e == exercise;
  if (!known) {
    std::string list;
    for (const std::string& e : ProtocolExercises()) list += (list.empty() ? "" : ", ") + e;
    return Status::Error("protocol exercise: unknown exercise '" + exercise +
                         "' (expected one of: " + list + ")");
  }
  if (num_frames < 2) return Status::Error("protocol num_frames: expected at least 2 frames");
  if (!(sway_deg >= 0 && sway_deg <= 10)) {
    return Status::Error("protocol sway_deg: expected 0..10 degrees");
  }
  if (!(range_scale > 0 && range_scale <= 1.5)) {
    return Status::Error("protocol range_scale: expected a scale in (0, 1.5]");
  }
  if (!(std::abs(knee_hip_flexion_deg) <= 90)) {
    return Status::Error("protocol knee_hip_flexion_deg: expected -90..90 degrees");
  }
  if (!(std::abs(arm_abduction_deg) <= 90) || !(std::abs(leg_abduction_deg) <= 45)) {
    return Status::Error(
        "protocol arm_abduction_deg / leg_abduction_deg: expected |arm| <= 90, |leg| <= 45");
  }
  if (!(axis_offset_m >= 0 && axis_offset_m <= 1)) {
    return Status::Error("protocol axis_offset_m: expected 0..1 m");
  }
  if (!std::isfinite(axis_offset_azimuth_deg)) {
    return Status::Error("protocol axis_offset_azimuth_deg: expected a finite angle");
  }
  if (!(std::abs(deg_per_frame) > 0 && std::abs(deg_per_frame) <= 45)) {
    return Status::Error("protocol deg_per_frame: expected 0 < |deg_per_frame| <= 45");
  }
  return Status::Ok();
}

StatusOr<KeyframeScript> ProtocolExerciseScript(const ProtocolMotionSpec& spec) {
  SFSAT_RETURN_IF_ERROR(spec.Check());
  std::string side, joint, role;
  if (!SplitExercise(spec.exercise, &side, &joint, &role)) {
    return Status::Error("protocol exercise '" + spec.exercise + "' is not a one-joint exercise");
  }
  const double mirror = side == "right" ? -1.0 : 1.0;
  const std::map<std::string, Eigen::Quaterniond> reference = ReferenceRotations(spec);

  KeyframeScript script;
  script.name = spec.exercise;
  script.description =
      "modeling protocol: " + (side.empty() ? joint : side + " " + joint) + " exercise";
  script.source_name = "protocol:" + spec.exercise;
  script.time_unit = KeyTimeUnit::kFrames;
  const double last = spec.num_frames - 1;
  double previous_frame = -1;
  for (const ExerciseKey& k : ExerciseKeys(joint, spec.range_scale)) {
    Keyframe key;
    key.time = std::round(k.phase * last);
    if (key.time <= previous_frame) continue;  // very short sequences drop keys
    previous_frame = key.time;
    // Stop at every key: no overshoot past the rest pose into the torso or past the
    // straight limb into hyperextension.
    key.ease = Ease::kInOut;
    key.role_rotations = reference;
    const Eigen::Vector3d xyz(k.xyz_deg.x(), mirror * k.xyz_deg.y(), mirror * k.xyz_deg.z());
    const Eigen::Quaterniond base =
        reference.count(role) ? reference.at(role) : Eigen::Quaterniond::Identity();
    // The exercise moves the limb from its reference placement, in world axes.
    key.role_rotations[role] = RotationFromEulerXyzDeg(xyz) * base;
    if (joint == "knee") {
      const std::string hip = side + "_hip";
      const Eigen::Quaterniond hip_base =
          reference.count(hip) ? reference.at(hip) : Eigen::Quaterniond::Identity();
      key.role_rotations[hip] =
          RotationFromEulerXyzDeg({spec.knee_hip_flexion_deg, 0, 0}) * hip_base;
    }
    script.keyframes.push_back(key);
  }
  SFSAT_RETURN_IF_ERROR(script.Check());
  return script;
}

StatusOr<std::vector<WorldAxesPose>> GenerateProtocolMotionInWorldAxes(
    const ProtocolMotionSpec& spec, const Skeleton& skeleton) {
  SFSAT_RETURN_IF_ERROR(spec.Check());
  if (skeleton.num_joints() == 0) return Status::Error("protocol: the skeleton has no joints");
  std::vector<WorldAxesPose> frames;
  if (spec.exercise == "turntable") {
    KeyframeScript still;
    still.source_name = "protocol:turntable";
    still.time_unit = KeyTimeUnit::kFrames;
    Keyframe key;
    key.role_rotations = ReferenceRotations(spec);
    still.keyframes.push_back(key);
    SFSAT_ASSIGN_OR_RETURN(frames,
                           SampleKeyframeScriptInWorldAxes(still, skeleton, spec.num_frames, 1.0));
  } else {
    SFSAT_ASSIGN_OR_RETURN(const KeyframeScript script, ProtocolExerciseScript(spec));
    SFSAT_ASSIGN_OR_RETURN(frames,
                           SampleKeyframeScriptInWorldAxes(script, skeleton, spec.num_frames, 1.0));
  }

  const Eigen::Vector3d root_rest = skeleton.WorldFromJointRest()[0].translation;
  // Rigid motion of the whole body about a vertical axis / ground point `pivot`:
  // the root moves to pivot + S (root - pivot) and turns by S.
  const auto apply_rigid = [&root_rest](const Eigen::Quaterniond& s, const Eigen::Vector3d& pivot,
                                        WorldAxesPose* pose) {
    const Eigen::Vector3d root = root_rest + pose->root_translation_m;
    pose->root_translation_m = pivot + s * (root - pivot) - root_rest;
    pose->joint_delta_in_world_axes[0] = (s * pose->joint_delta_in_world_axes[0]).normalized();
  };

  if (spec.sway_deg > 0) {
    // A few slow sinusoids with seeded frequencies and phases per axis, shifted to be
    // zero at frame 0 and scaled to peak near sway_deg.
    std::mt19937_64 rng(spec.seed);
    struct Wave {
      double amplitude, cycles_per_frame, phase;
    };
    std::vector<Wave> waves[2];
    for (auto& axis_waves : waves) {
      for (int j = 0; j < 3; ++j) {
        Wave w;
        w.amplitude = 0.5 + 0.5 * Uniform01(rng);
        w.cycles_per_frame = 0.01 + 0.04 * Uniform01(rng);
        w.phase = 2.0 * kPi * Uniform01(rng);
        axis_waves.push_back(w);
      }
    }
    std::vector<Eigen::Vector2d> sway(frames.size(), Eigen::Vector2d::Zero());
    double peak = 0.0;
    for (size_t f = 0; f < frames.size(); ++f) {
      for (int a = 0; a < 2; ++a) {
        for (const Wave& w : waves[a]) {
          sway[f][a] += w.amplitude * (std::sin(2.0 * kPi * w.cycles_per_frame * f + w.phase) -
                                       std::sin(w.phase));
        }
      }
      peak = std::max(peak, sway[f].norm());
    }
    const double scale = peak > 0 ? spec.sway_deg / peak : 0.0;
    const Eigen::Vector3d pivot(root_rest.x(), root_rest.y(), 0.0);
    for (size_t f = 0; f < frames.size(); ++f) {
      const Eigen::Vector3d aa(DegToRad(sway[f][0] * scale), DegToRad(sway[f][1] * scale), 0.0);
      apply_rigid(QuaternionFromAngleAxis(aa), pivot, &frames[f]);
    }
  }

  if (spec.exercise == "turntable") {
    const double azimuth = DegToRad(spec.axis_offset_azimuth_deg);
    // Azimuth measured from +Y, counter-clockwise seen from above (towards -X).
    const Eigen::Vector3d offset(-std::sin(azimuth), std::cos(azimuth), 0.0);
    const Eigen::Vector3d pivot =
        Eigen::Vector3d(root_rest.x(), root_rest.y(), 0.0) + spec.axis_offset_m * offset;
    for (size_t f = 0; f < frames.size(); ++f) {
      const Eigen::Quaterniond turn(
          Eigen::AngleAxisd(DegToRad(spec.deg_per_frame * f), Eigen::Vector3d::UnitZ()));
      apply_rigid(turn, pivot, &frames[f]);
    }
  }
  return frames;
}

StatusOr<std::vector<SkeletonPose>> GenerateProtocolMotion(const ProtocolMotionSpec& spec,
                                                           const Skeleton& skeleton) {
  SFSAT_ASSIGN_OR_RETURN(const std::vector<WorldAxesPose> world,
                         GenerateProtocolMotionInWorldAxes(spec, skeleton));
  std::vector<SkeletonPose> poses;
  poses.reserve(world.size());
  for (const WorldAxesPose& p : world) poses.push_back(PoseFromWorldAxesPose(skeleton, p));
  return poses;
}

}  // namespace sfsat
