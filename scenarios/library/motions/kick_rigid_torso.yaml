# kick: front kick with the right leg: chamber, extend, re-chamber, back to rest
# Rotations: world-aligned rest axes (x right, y forward, z up), intrinsic XYZ
# Euler degrees; see docs/scenarios.md. Unmentioned channels carry over.
name: kick_rigid_torso
description: "(rigid torso: no spine or chest motion) front kick with the right leg: chamber, extend, re-chamber, back to rest"
fps: 30
keyframes:
  - frame: 0
    rest: true
  - frame: 10
    rotations_deg:
      right_hip: [20, 0, 0]
      right_knee: [-60, 0, 0]
      left_shoulder: [5, 0, 0]
      right_shoulder: [5, 0, 0]
      left_elbow: [25, 0, 0]
      right_elbow: [25, 0, 0]
  - frame: 20
    rotations_deg:
      right_hip: [60, 0, 0]
      right_knee: [-95, 0, 0]
      left_shoulder: [10, 10, 0]
      right_shoulder: [0, -10, 0]
  - frame: 28
    rotations_deg:
      right_hip: [80, 0, 0]
      right_knee: [-5, 0, 0]
      right_ankle: [-20, 0, 0]
      left_shoulder: [15, 20, 0]
      right_shoulder: [-5, -20, 0]
  - frame: 33
    rotations_deg:
      right_hip: [76, 0, 0]
      right_knee: [-12, 0, 0]
  - frame: 42
    rotations_deg:
      right_hip: [55, 0, 0]
      right_knee: [-95, 0, 0]
      right_ankle: [0, 0, 0]
      left_shoulder: [10, 5, 0]
      right_shoulder: [0, -5, 0]
  - frame: 51
    rotations_deg:
      right_hip: [12, 0, 0]
      right_knee: [-35, 0, 0]
      left_shoulder: [0, 0, 0]
      right_shoulder: [0, 0, 0]
      left_elbow: [10, 0, 0]
      right_elbow: [10, 0, 0]
  - frame: 59
    ease: in_out
    rest: true
