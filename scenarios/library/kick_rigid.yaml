# kick_rigid: kick with the spine and chest held still, so the paper's 9-part model (one rigid torso from pelvis to head) can represent it exactly, as in the paper's synthetic sequences
name: kick_rigid
description: "rigid torso: front kick with the right leg (the paper's synthetic KICK)"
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
  path: motions/kick_rigid_torso.yaml
num_frames: 60
fps: 30
noise_profile: clean
seed: 1
