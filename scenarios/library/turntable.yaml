# turntable: modeling protocol: the subject stands still on a turntable, one revolution in 30 frames about an off-centre axis
name: turntable
description: "modeling protocol: the subject stands still on a turntable, one revolution in 30 frames about an off-centre axis"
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
  exercise: turntable
  axis_offset_m: 0.04
  axis_offset_azimuth_deg: 30
  deg_per_frame: 11.7
num_frames: 30
fps: 30
noise_profile: clean
seed: 1
