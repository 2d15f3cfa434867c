# kungfu: horse stance with punches, a cross step (legs crossing), a side kick, crane stance, the left leg crossing behind
# Rotations: world-aligned rest axes (x right, y forward, z up), intrinsic XYZ
# Euler degrees; see docs/scenarios.md. Unmentioned channels carry over.
name: kungfu
description: "horse stance with punches, a cross step (legs crossing), a side kick, crane stance, the left leg crossing behind"
fps: 30
keyframes:
  - frame: 0
    rest: true
  - frame: 20
    root_translation_m: [0, 0, -0.0980102]
    rotations_deg:
      left_hip: [28, 15, 0]
      left_knee: [-56, 0, 0]
      left_ankle: [28, 0, 0]
      right_hip: [28, -15, 0]
      right_knee: [-56, 0, 0]
      right_ankle: [28, 0, 0]
      left_shoulder: [40, -15, -20]
      left_elbow: [110, 0, 0]
      right_shoulder: [20, 15, 20]
      right_elbow: [120, 0, 0]
  - frame: 32
    rotations_deg:
      right_shoulder: [88, 35, 0]
      right_elbow: [0, 0, 0]
      chest: [0, 0, 20]
  - frame: 42
    rotations_deg:
      left_shoulder: [40, -15, -20]
      left_elbow: [110, 0, 0]
      right_shoulder: [20, 15, 20]
      right_elbow: [120, 0, 0]
      chest: [0, 0, 0]
  - frame: 52
    rotations_deg:
      left_shoulder: [88, -35, 0]
      left_elbow: [0, 0, 0]
      chest: [0, 0, -20]
  - frame: 62
    rotations_deg:
      left_shoulder: [40, -15, -20]
      left_elbow: [110, 0, 0]
      right_shoulder: [20, 15, 20]
      right_elbow: [120, 0, 0]
      chest: [0, 0, 0]
  - frame: 78
    root_translation_m: [0, 0, 0]
    rotations_deg:
      left_hip: [5, 0, 0]
      left_knee: [-10, 0, 0]
      left_ankle: [5, 0, 0]
      right_hip: [22, 32, 0]
      right_knee: [-25, 0, 0]
      right_ankle: [5, 0, 0]
  - frame: 92
    rotations_deg:
      right_hip: [10, 30, 0]
      right_knee: [-8, 0, 0]
      right_ankle: [0, 0, 0]
  - frame: 104
    rotations_deg:
      left_hip: [0, 0, 0]
      left_knee: [0, 0, 0]
      left_ankle: [0, 0, 0]
      right_hip: [0, 0, 0]
      right_knee: [0, 0, 0]
      right_ankle: [0, 0, 0]
      left_shoulder: [40, -15, -20]
      left_elbow: [110, 0, 0]
      right_shoulder: [20, 15, 20]
      right_elbow: [120, 0, 0]
  - frame: 118
    rotations_deg:
      left_hip: [10, 45, 0]
      left_knee: [-100, 0, 0]
      spine: [0, 12, 0]
      left_shoulder: [30, -5, -30]
      right_shoulder: [10, -20, 0]
  - frame: 126
    rotations_deg:
      left_hip: [5, 65, 0]
      left_knee: [-5, 0, 0]
      spine: [0, 25, 0]
      left_ankle: [10, 0, 0]
  - frame: 134
    hold_frames: 4
    rotations_deg:
      left_hip: [5, 62, 0]
      left_knee: [-8, 0, 0]
  - frame: 148
    rotations_deg:
      left_hip: [10, 30, 0]
      left_knee: [-90, 0, 0]
      spine: [0, 8, 0]
      left_ankle: [0, 0, 0]
  - frame: 160
    rotations_deg:
      left_hip: [0, 0, 0]
      left_knee: [0, 0, 0]
      spine: [0, 0, 0]
  - frame: 174
    rotations_deg:
      left_hip: [75, 0, 0]
      left_knee: [-100, 0, 0]
      left_ankle: [-20, 0, 0]
      left_shoulder: [0, 65, 0]
      right_shoulder: [0, -65, 0]
      left_elbow: [10, 0, 0]
      right_elbow: [10, 0, 0]
  - frame: 186
    rotations_deg:
      left_hip: [-10, -30, 0]
      left_knee: [-20, 0, 0]
      left_ankle: [0, 0, 0]
      left_shoulder: [20, 0, 0]
      right_shoulder: [20, 0, 0]
  - frame: 199
    ease: in_out
    rest: true
