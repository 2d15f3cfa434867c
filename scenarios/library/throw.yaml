# throw: overhand throw, the arm ending against the torso (analogue of THROW)
name: throw
description: "overhand throw, the arm ending against the torso (analogue of THROW)"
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
  path: motions/throw.yaml
num_frames: 155
fps: 30
noise_profile: clean
seed: 1
