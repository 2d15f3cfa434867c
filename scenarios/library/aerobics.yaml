# aerobics: aerobics with straight arms rolling about their own axes (analogue of AEROBICS)
name: aerobics
description: "aerobics with straight arms rolling about their own axes (analogue of AEROBICS)"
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
  path: motions/aerobics.yaml
num_frames: 110
fps: 30
noise_profile: clean
seed: 1
