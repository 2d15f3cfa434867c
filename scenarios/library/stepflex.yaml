# stepflex: bend at the waist, a step, a side bend (analogue of STEP-FLEX)
name: stepflex
description: "bend at the waist, a step, a side bend (analogue of STEP-FLEX)"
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
  path: motions/stepflex.yaml
num_frames: 90
fps: 30
noise_profile: clean
seed: 1
