// Motion generators for the modeling protocol (Cheung, Baker & Kanade, Part II §2):
// eight one-joint exercises and a turntable sequence.
//
// Exercises ("calib_<side>_<joint>", side left/right, joint shoulder/elbow/hip/knee):
// only the named joint moves, through a wide range; every other joint keeps a fixed
// rotation (identity, except the knee exercises, which hold the hip flexed by
// knee_hip_flexion_deg for the whole sequence so the foot clears the floor). The
// motions, in world-aligned rest axes (scenarios/motion/keyframe_script.h), assume
// limbs hanging at rest:
//   shoulder: straight arm forward (90 deg), sideways (70), back (40), then a circle;
//   elbow:    straight -> 125 deg flexion -> straight -> 125 -> straight (frame 0 and
//             the last frame are straight);
//   hip:      straight leg forward (60), backward (30), sideways (40);
//   knee:     straight -> 110 deg flexion -> straight -> 110 -> straight.
// Beyond the paper, "calib_waist": the upper body turns about the spine joint (role
// "spine"), legs still: forward bend (35), sideways to either side (25), back (15), then
// a twist either way about the spine (35).
// Optional sway: a small, smooth, seeded rigid rotation of the whole body about the
// point on the ground below the root joint (the involuntary sway of a standing person),
// zero at frame 0.
//
// Turntable: the subject stands still in its reference pose (the rest pose, plus an
// optional extra arm / leg abduction) on a turntable that turns counter-clockwise seen
// from above by deg_per_frame per frame about a vertical axis axis_offset_m away from
// the root joint, so neither the axis nor the speed is a round number the tracker could
// assume.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/skeleton/skeleton.h"
#include "core/util/status.h"
#include "scenarios/motion/keyframe_script.h"

namespace sfsat {

struct ProtocolMotionSpec {
  // "calib_left_shoulder", "calib_right_shoulder", "calib_left_elbow",
  // "calib_right_elbow", "calib_left_hip", "calib_right_hip", "calib_left_knee",
  // "calib_right_knee", "calib_waist" or "turntable".
  std::string exercise;
  // Frames to generate; the exercise's motion spans them all (about 40 for the paper's
  // exercises, 30 for the turntable).
  int num_frames = 40;
  // Peak sway angle of the whole body (deg); 0 = perfectly still.
  double sway_deg = 0.0;
  // Seeds the sway.
  uint64_t seed = 1;
  // Scales the exercise amplitudes (1 = the ranges above); < 1 for stiff avatars.
  double range_scale = 1.0;
  // Knee exercises: hip flexion held during the whole sequence (deg).
  double knee_hip_flexion_deg = 30.0;
  // Extra abduction of both arms / legs from the rest pose in every protocol sequence
  // (deg), for avatars whose rest pose has the limbs against the body.
  double arm_abduction_deg = 0.0;
  double leg_abduction_deg = 0.0;
  // Turntable: distance of the rotation axis from the root joint (m), the direction of
  // that offset (azimuth in deg from +Y, counter-clockwise seen from above) and the
  // speed (deg per frame, counter-clockwise seen from above; 11.7 x 30 frames = 351 deg,
  // about one revolution).
  double axis_offset_m = 0.04;
  double axis_offset_azimuth_deg = 30.0;
  double deg_per_frame = 11.7;

  Status Check() const;  // names the offending field
};

// The list of valid exercise names, in protocol order (8 limb exercises, the waist, then
// "turntable").
const std::vector<std::string>& ProtocolExercises();

// The exercise as a keyframe script in frame units (no sway, no turntable); fails for
// "turntable" or unknown names.
StatusOr<KeyframeScript> ProtocolExerciseScript(const ProtocolMotionSpec& spec);

// World-axes poses of the protocol sequence (joint rotations + root motion).
StatusOr<std::vector<WorldAxesPose>> GenerateProtocolMotionInWorldAxes(
    const ProtocolMotionSpec& spec, const Skeleton& skeleton);
StatusOr<std::vector<SkeletonPose>> GenerateProtocolMotion(const ProtocolMotionSpec& spec,
                                                           const Skeleton& skeleton);

}  // namespace sfsat
