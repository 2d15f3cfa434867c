# kick_small (CI): front kick with the right leg (the paper's synthetic KICK)
name: kick_small
description: "front kick with the right leg (the paper's synthetic KICK)"
avatar:
  source: builtin:default
rig:
  num_cameras: 4
  radius_m: 3.5
  height_m: 1.4
  target_in_world: [0.0, 0.0, 0.95]
  width: 160
  height: 120
  horizontal_fov_deg: 50
motion:
  type: keyframes
  path: ../motions/kick.yaml
num_frames: 8
fps: 30
noise_profile: clean
seed: 1
