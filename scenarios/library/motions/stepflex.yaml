# stepflex: bend forward at the waist and back, a knee-up step, a side bend with the left arm overhead
# Rotations: world-aligned rest axes (x right, y forward, z up), intrinsic XYZ
# Euler degrees; see docs/scenarios.md. Unmentioned channels carry over.
name: stepflex
description: "bend forward at the waist and back, a knee-up step, a side bend with the left arm overhead"
fps: 30
keyframes:
  - frame: 0
    rest: true
  - frame: 16
    rotations_deg:
      spine: [-30, 0, 0]
      chest: [-15, 0, 0]
      neck: [10, 0, 0]
      left_shoulder: [25, -20, 0]
      right_shoulder: [25, 20, 0]
  - frame: 28
    rotations_deg:
      spine: [-50, 0, 0]
      chest: [-20, 0, 0]
      neck: [20, 0, 0]
      left_shoulder: [55, -25, 0]
      right_shoulder: [55, 25, 0]
      left_elbow: [10, 0, 0]
      right_elbow: [10, 0, 0]
  - frame: 42
    rotations_deg:
      spine: [0, 0, 0]
      chest: [0, 0, 0]
      neck: [0, 0, 0]
      left_shoulder: [0, 0, 0]
      right_shoulder: [0, 0, 0]
      left_elbow: [0, 0, 0]
      right_elbow: [0, 0, 0]
  - frame: 54
    rotations_deg:
      right_hip: [45, 0, 0]
      right_knee: [-60, 0, 0]
      left_shoulder: [30, 0, 0]
      right_shoulder: [-20, 0, 0]
  - frame: 64
    rotations_deg:
      right_hip: [0, 0, 0]
      right_knee: [0, 0, 0]
      left_shoulder: [0, 0, 0]
      right_shoulder: [0, 0, 0]
  - frame: 78
    rotations_deg:
      spine: [0, 20, 0]
      chest: [0, 10, 0]
      left_shoulder: [0, 125, 0]
      left_elbow: [15, 0, 0]
  - frame: 89
    ease: in_out
    rest: true
