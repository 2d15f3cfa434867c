# calib_right_elbow_sway: modeling protocol: right elbow exercise with the body swaying by up to 1 degree
name: calib_right_elbow_sway
description: "modeling protocol: right elbow exercise, the body swaying by up to 1 degree"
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
  sway_deg: 1.0
num_frames: 40
fps: 30
noise_profile: clean
seed: 1
