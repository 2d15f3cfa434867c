# stillmarch: marching on the spot: alternating knee lifts with opposite arm swing
# Rotations: world-aligned rest axes (x right, y forward, z up), intrinsic XYZ
# Euler degrees; see docs/scenarios.md. Unmentioned channels carry over.
name: stillmarch
description: "marching on the spot: alternating knee lifts with opposite arm swing"
fps: 30
keyframes:
  - frame: 0
    rest: true
  - frame: 17
    rotations_deg:
      left_hip: [60, 0, 0]
      left_knee: [-80, 0, 0]
      left_ankle: [-10, 0, 0]
      right_hip: [0, 0, 0]
      right_knee: [0, 0, 0]
      right_ankle: [0, 0, 0]
      right_shoulder: [40, 0, 0]
      right_elbow: [50, 0, 0]
      left_shoulder: [-25, 0, 0]
      left_elbow: [20, 0, 0]
      spine: [0, 0, 5]
  - frame: 26
    rotations_deg:
      left_hip: [0, 0, 0]
      left_knee: [0, 0, 0]
      left_ankle: [0, 0, 0]
      left_shoulder: [0, 0, 0]
      right_shoulder: [0, 0, 0]
      left_elbow: [15, 0, 0]
      right_elbow: [15, 0, 0]
      spine: [0, 0, 0]
  - frame: 35
    rotations_deg:
      right_hip: [60, 0, 0]
      right_knee: [-80, 0, 0]
      right_ankle: [-10, 0, 0]
      left_hip: [0, 0, 0]
      left_knee: [0, 0, 0]
      left_ankle: [0, 0, 0]
      left_shoulder: [40, 0, 0]
      left_elbow: [50, 0, 0]
      right_shoulder: [-25, 0, 0]
      right_elbow: [20, 0, 0]
      spine: [0, 0, -5]
  - frame: 44
    rotations_deg:
      right_hip: [0, 0, 0]
      right_knee: [0, 0, 0]
      right_ankle: [0, 0, 0]
      left_shoulder: [0, 0, 0]
      right_shoulder: [0, 0, 0]
      left_elbow: [15, 0, 0]
      right_elbow: [15, 0, 0]
      spine: [0, 0, 0]
  - frame: 53
    rotations_deg:
      left_hip: [60, 0, 0]
      left_knee: [-80, 0, 0]
      left_ankle: [-10, 0, 0]
      right_hip: [0, 0, 0]
      right_knee: [0, 0, 0]
      right_ankle: [0, 0, 0]
      right_shoulder: [40, 0, 0]
      right_elbow: [50, 0, 0]
      left_shoulder: [-25, 0, 0]
      left_elbow: [20, 0, 0]
      spine: [0, 0, 5]
  - frame: 62
    rotations_deg:
      left_hip: [0, 0, 0]
      left_knee: [0, 0, 0]
      left_ankle: [0, 0, 0]
      left_shoulder: [0, 0, 0]
      right_shoulder: [0, 0, 0]
      left_elbow: [15, 0, 0]
      right_elbow: [15, 0, 0]
      spine: [0, 0, 0]
  - frame: 71
    rotations_deg:
      right_hip: [60, 0, 0]
      right_knee: [-80, 0, 0]
      right_ankle: [-10, 0, 0]
      left_hip: [0, 0, 0]
      left_knee: [0, 0, 0]
      left_ankle: [0, 0, 0]
      left_shoulder: [40, 0, 0]
      left_elbow: [50, 0, 0]
      right_shoulder: [-25, 0, 0]
      right_elbow: [20, 0, 0]
      spine: [0, 0, -5]
  - frame: 80
    rotations_deg:
      right_hip: [0, 0, 0]
      right_knee: [0, 0, 0]
      right_ankle: [0, 0, 0]
      left_shoulder: [0, 0, 0]
      right_shoulder: [0, 0, 0]
      left_elbow: [15, 0, 0]
      right_elbow: [15, 0, 0]
      spine: [0, 0, 0]
  - frame: 89
    rotations_deg:
      left_hip: [60, 0, 0]
      left_knee: [-80, 0, 0]
      left_ankle: [-10, 0, 0]
      right_hip: [0, 0, 0]
      right_knee: [0, 0, 0]
      right_ankle: [0, 0, 0]
      right_shoulder: [40, 0, 0]
      right_elbow: [50, 0, 0]
      left_shoulder: [-25, 0, 0]
      left_elbow: [20, 0, 0]
      spine: [0, 0, 5]
  - frame: 98
    rotations_deg:
      left_hip: [0, 0, 0]
      left_knee: [0, 0, 0]
      left_ankle: [0, 0, 0]
      left_shoulder: [0, 0, 0]
      right_shoulder: [0, 0, 0]
      left_elbow: [15, 0, 0]
      right_elbow: [15, 0, 0]
      spine: [0, 0, 0]
  - frame: 107
    rotations_deg:
      right_hip: [60, 0, 0]
      right_knee: [-80, 0, 0]
      right_ankle: [-10, 0, 0]
      left_hip: [0, 0, 0]
      left_knee: [0, 0, 0]
      left_ankle: [0, 0, 0]
      left_shoulder: [40, 0, 0]
      left_elbow: [50, 0, 0]
      right_shoulder: [-25, 0, 0]
      right_elbow: [20, 0, 0]
      spine: [0, 0, -5]
  - frame: 116
    rotations_deg:
      right_hip: [0, 0, 0]
      right_knee: [0, 0, 0]
      right_ankle: [0, 0, 0]
      left_shoulder: [0, 0, 0]
      right_shoulder: [0, 0, 0]
      left_elbow: [15, 0, 0]
      right_elbow: [15, 0, 0]
      spine: [0, 0, 0]
  - frame: 125
    rotations_deg:
      left_hip: [60, 0, 0]
      left_knee: [-80, 0, 0]
      left_ankle: [-10, 0, 0]
      right_hip: [0, 0, 0]
      right_knee: [0, 0, 0]
      right_ankle: [0, 0, 0]
      right_shoulder: [40, 0, 0]
      right_elbow: [50, 0, 0]
      left_shoulder: [-25, 0, 0]
      left_elbow: [20, 0, 0]
      spine: [0, 0, 5]
  - frame: 134
    rotations_deg:
      left_hip: [0, 0, 0]
      left_knee: [0, 0, 0]
      left_ankle: [0, 0, 0]
      left_shoulder: [0, 0, 0]
      right_shoulder: [0, 0, 0]
      left_elbow: [15, 0, 0]
      right_elbow: [15, 0, 0]
      spine: [0, 0, 0]
  - frame: 157
    ease: in_out
    rest: true
