# walk_cmu: real motion capture: CMU trial 131_01 (start, walk, stop) retargeted onto the default avatar
name: walk_cmu
description: "real motion capture: CMU trial 131_01 (start, walk, stop) retargeted onto the default avatar"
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
  path: ${SHARED_DATA}/mocap/cmu_131_01_start_walk_stop.bvh
  retarget_map: ../data/maps/cmu_to_canonical.yaml
  first_frame: 0
num_frames: 240
fps: 30
noise_profile: clean
seed: 1
