# salsa_cmu: real motion capture: CMU trial 61_05 (salsa, the follower) on a DAZ-style rig, retargeted onto the default avatar
name: salsa_cmu
description: "real motion capture: CMU trial 61_05 (salsa, the follower) on a DAZ-style rig, retargeted onto the default avatar"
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
  type: bvh
  path: ${SHARED_DATA}/mocap/cmu_61_05_salsa_daz.bvh
  retarget_map: ../data/maps/daz_to_canonical.yaml
  first_frame: 240
num_frames: 120
fps: 30
noise_profile: clean
seed: 1
