# calib_right_elbow: modeling protocol: right elbow exercise (only that joint moves)
name: calib_right_elbow
description: "modeling protocol: right elbow exercise (only that joint moves)"
avatar:
  source: builtin:default
rig:
  num_cameras: 8
  radius_m: 3.5
  height_m: 1.4
  target_in_world: [0.0, 0.0, 0.95]
  width: 640
  height: 480
  horizontal_fov_deg: 50
motion:
  type: protocol
  exercise: calib_right_elbow
  sway_deg: 0.0
num_frames: 40
fps: 30
noise_profile: clean
seed: 1
