# throw: overhand throw with the right arm: wind-up, step, release, follow-through with the arm across the body
# Rotations: world-aligned rest axes (x right, y forward, z up), intrinsic XYZ
# Euler degrees; see docs/scenarios.md. Unmentioned channels carry over.
name: throw
description: "overhand throw with the right arm: wind-up, step, release, follow-through with the arm across the body"
fps: 30
keyframes:
  - frame: 0
    rest: true
  - frame: 30
    rotations_deg:
      right_shoulder: [-10, -55, -85]
      right_elbow: [95, 0, 0]
      left_shoulder: [60, -10, 0]
      left_elbow: [30, 0, 0]
      chest: [0, 0, -30]
      spine: [5, 0, 0]
      left_hip: [25, 0, 0]
      left_knee: [-45, 0, 0]
      left_ankle: [10, 0, 0]
  - frame: 42
    hold_frames: 6
    rotations_deg:
      right_shoulder: [-15, -60, -95]
      right_elbow: [100, 0, 0]
  - frame: 60
    root_translation_m: [0, 0, -0.03]
    rotations_deg:
      right_shoulder: [110, 0, 0]
      right_elbow: [35, 0, 0]
      left_shoulder: [10, 0, 0]
      left_elbow: [40, 0, 0]
      chest: [0, 0, 15]
      spine: [-10, 0, 0]
      left_hip: [25, 0, 0]
      left_knee: [-10, 0, 0]
      left_ankle: [-15, 0, 0]
      right_hip: [-12, 0, 0]
      right_ankle: [12, 0, 0]
  - frame: 68
    rotations_deg:
      right_shoulder: [70, 40, 0]
      right_elbow: [10, 0, 0]
      chest: [0, 0, 25]
      spine: [-20, 0, 0]
  - frame: 82
    rotations_deg:
      right_shoulder: {axis: [-0.0868, 0.0868, 0.9924], angle_deg: 90.44}
      right_elbow: [125, 0, 0]
      chest: [0, 0, 20]
      spine: [-15, 0, 0]
  - frame: 100
    hold_frames: 10
    rotations_deg:
      right_shoulder: {axis: [-0.117, 0.083, 0.9897], angle_deg: 95.19}
      right_elbow: [128, 0, 0]
      chest: [0, 0, 10]
      spine: [-5, 0, 0]
  - frame: 130
    root_translation_m: [0, 0, 0]
    rotations_deg:
      right_shoulder: [5, 10, 20]
      right_elbow: [20, 0, 0]
      chest: [0, 0, 0]
      spine: [0, 0, 0]
      left_shoulder: [0, -5, 0]
      left_elbow: [10, 0, 0]
      left_hip: [0, 0, 0]
      left_knee: [0, 0, 0]
      left_ankle: [0, 0, 0]
      right_hip: [0, 0, 0]
      right_ankle: [0, 0, 0]
  - frame: 154
    ease: in_out
    rest: true
