# aerobics: arms out and rolling about their own axes, overhead with a half squat, side leg lifts
# Rotations: world-aligned rest axes (x right, y forward, z up), intrinsic XYZ
# Euler degrees; see docs/scenarios.md. Unmentioned channels carry over.
name: aerobics
description: "arms out and rolling about their own axes, overhead with a half squat, side leg lifts"
fps: 30
keyframes:
  - frame: 0
    rest: true
  - frame: 12
    rotations_deg:
      left_shoulder: [0, 60, 0]
      right_shoulder: [0, -60, 0]
  - frame: 22
    rotations_deg:
      left_shoulder: [75, 60, 0]
      right_shoulder: [75, -60, 0]
  - frame: 34
    rotations_deg:
      left_shoulder: [-70, 60, 0]
      right_shoulder: [-70, -60, 0]
  - frame: 44
    rotations_deg:
      left_shoulder: [0, 60, 0]
      right_shoulder: [0, -60, 0]
  - frame: 56
    root_translation_m: [0, 0, -0.101836]
    rotations_deg:
      left_shoulder: [0, 140, 0]
      right_shoulder: [0, -140, 0]
      left_hip: [28, 0, 0]
      left_knee: [-56, 0, 0]
      left_ankle: [28, 0, 0]
      right_hip: [28, 0, 0]
      right_knee: [-56, 0, 0]
      right_ankle: [28, 0, 0]
  - frame: 66
    root_translation_m: [0, 0, 0]
    rotations_deg:
      left_shoulder: [0, 60, 0]
      right_shoulder: [0, -60, 0]
      left_hip: [0, 0, 0]
      left_knee: [0, 0, 0]
      left_ankle: [0, 0, 0]
      right_hip: [0, 0, 0]
      right_knee: [0, 0, 0]
      right_ankle: [0, 0, 0]
  - frame: 78
    rotations_deg:
      left_shoulder: [90, -30, 0]
      right_shoulder: [90, 30, 0]
      left_hip: [0, 30, 0]
      spine: [0, 8, 0]
  - frame: 88
    rotations_deg:
      left_shoulder: [90, -30, 0]
      right_shoulder: [90, 30, 0]
      left_hip: [0, 0, 0]
      spine: [0, 0, 0]
  - frame: 98
    rotations_deg:
      left_shoulder: [0, 50, 0]
      right_shoulder: [0, -50, 0]
      right_hip: [0, -30, 0]
      spine: [0, -8, 0]
  - frame: 109
    ease: in_out
    rest: true
