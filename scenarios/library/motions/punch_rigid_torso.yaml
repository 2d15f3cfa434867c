# punch: guard, right and left straight punches, a right hook across the chest, left forearm against the belly
# Rotations: world-aligned rest axes (x right, y forward, z up), intrinsic XYZ
# Euler degrees; see docs/scenarios.md. Unmentioned channels carry over.
name: punch_rigid_torso
description: "(rigid torso: no spine or chest motion) guard, right and left straight punches, a right hook across the chest, left forearm against the belly"
fps: 30
keyframes:
  - frame: 0
    rest: true
  - frame: 12
    rotations_deg:
      left_shoulder: [35, -20, -20]
      left_elbow: [120, 0, 0]
      right_shoulder: [35, 20, 20]
      right_elbow: [120, 0, 0]
  - frame: 20
    rotations_deg:
      right_shoulder: [85, 35, 0]
      right_elbow: [5, 0, 0]
  - frame: 28
    rotations_deg:
      left_shoulder: [35, -20, -20]
      left_elbow: [120, 0, 0]
      right_shoulder: [35, 20, 20]
      right_elbow: [120, 0, 0]
  - frame: 36
    rotations_deg:
      left_shoulder: [85, -35, 0]
      left_elbow: [5, 0, 0]
  - frame: 44
    rotations_deg:
      left_shoulder: [35, -20, -20]
      left_elbow: [120, 0, 0]
      right_shoulder: [35, 20, 20]
      right_elbow: [120, 0, 0]
  - frame: 52
    rotations_deg:
      right_shoulder: [75, 60, 60]
      right_elbow: [70, 0, 0]
  - frame: 58
    rotations_deg:
      left_shoulder: [35, -20, -20]
      left_elbow: [120, 0, 0]
      right_shoulder: [35, 20, 20]
      right_elbow: [120, 0, 0]
  - frame: 65
    rotations_deg:
      left_shoulder: {axis: [-0.0868, -0.0868, -0.9924], angle_deg: 90.44}
      left_elbow: [125, 0, 0]
      right_shoulder: [20, 15, 10]
      right_elbow: [60, 0, 0]
  - frame: 71
    rotations_deg:
      left_shoulder: {axis: [-0.117, -0.083, -0.9897], angle_deg: 95.19}
      left_elbow: [128, 0, 0]
