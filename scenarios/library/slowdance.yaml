# slowdance: slow dance with turns and legs crossing (analogue of SLOWDANCE)
name: slowdance
description: "slow dance with turns and legs crossing (analogue of SLOWDANCE)"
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
  type: keyframes
  path: motions/slowdance.yaml
num_frames: 270
fps: 30
noise_profile: clean
seed: 1
