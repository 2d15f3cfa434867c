# basketball_cmu: real motion capture: CMU trial 06_14 (basketball crossover dribble and shot) on an iClone rig, retargeted onto the default avatar
name: basketball_cmu
description: "real motion capture: CMU trial 06_14 (basketball crossover dribble and shot) on an iClone rig, retargeted onto the default avatar"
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
  path: ${SHARED_DATA}/mocap/cmu_06_14_basketball_iclone.bvh
  retarget_map: ../data/maps/iclone_to_canonical.yaml
  first_frame: 1
num_frames: 118
fps: 30
noise_profile: clean
seed: 1
