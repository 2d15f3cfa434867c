# slowdance: slow dance holding a partner: weight shifts, a slow turn, legs crossing in front and behind
# Rotations: world-aligned rest axes (x right, y forward, z up), intrinsic XYZ
# Euler degrees; see docs/scenarios.md. Unmentioned channels carry over.
name: slowdance
description: "slow dance holding a partner: weight shifts, a slow turn, legs crossing in front and behind"
fps: 30
keyframes:
  - frame: 0
    rest: true
  - frame: 30
    rotations_deg:
      left_shoulder: [60, -5, -30]
      left_elbow: [80, 0, 0]
      right_shoulder: [45, 10, 20]
      right_elbow: [95, 0, 0]
      spine: [0, 5, 0]
  - frame: 60
    root_translation_m: [0.03, 0, 0]
    root_rotation_deg: [0, 0, 30]
    rotations_deg:
      spine: [0, -5, 0]
      left_knee: [-15, 0, 0]
      left_hip: [8, 0, 0]
      left_ankle: [7, 0, 0]
  - frame: 95
    root_translation_m: [0, 0, 0]
    root_rotation_deg: [0, 0, 60]
    rotations_deg:
      spine: [0, 0, 0]
      left_knee: [-8, 0, 0]
      left_hip: [4, 0, 0]
      left_ankle: [4, 0, 0]
      right_hip: [18, 32, 0]
      right_knee: [-20, 0, 0]
      right_ankle: [2, 0, 0]
  - frame: 125
    root_rotation_deg: [0, 0, 80]
    rotations_deg:
      right_hip: [6, 18, 0]
      right_knee: [-6, 0, 0]
      right_ankle: [0, 0, 0]
      left_knee: [0, 0, 0]
      left_hip: [0, 0, 0]
      left_ankle: [0, 0, 0]
  - frame: 150
    root_rotation_deg: [0, 0, 70]
    rotations_deg:
      right_hip: [0, 0, 0]
      right_knee: [0, 0, 0]
      spine: [0, -6, 0]
  - frame: 180
    root_translation_m: [-0.03, 0, 0]
    root_rotation_deg: [0, 0, 35]
    rotations_deg:
      left_hip: [-12, -30, 0]
      left_knee: [-25, 0, 0]
      right_knee: [-10, 0, 0]
      right_hip: [5, 0, 0]
      right_ankle: [5, 0, 0]
      spine: [0, 4, 0]
  - frame: 210
    root_translation_m: [0, 0, 0]
    root_rotation_deg: [0, 0, 0]
    rotations_deg:
      left_hip: [0, 0, 0]
      left_knee: [0, 0, 0]
      right_knee: [0, 0, 0]
      right_hip: [0, 0, 0]
      right_ankle: [0, 0, 0]
      spine: [0, 0, 0]
      left_shoulder: [70, 0, -40]
      left_elbow: [70, 0, 0]
  - frame: 240
    rotations_deg:
      left_shoulder: [60, -5, -30]
      left_elbow: [80, 0, 0]
      right_shoulder: [45, 10, 20]
      right_elbow: [95, 0, 0]
      spine: [0, 5, 0]
  - frame: 269
    ease: in_out
    rest: true
