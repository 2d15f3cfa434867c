# The default subject (builtin:default avatar): the modeling protocol and every motion
# of the library, the keyframed ones and the real motion capture clips, at the library's
# full settings (8 cameras, 640x480).
name: default
description: "default subject: modeling protocol (8 one-joint exercises, the waist, the turntable) and the motion library"
modeling:
  - calib_left_shoulder
  - calib_right_shoulder
  - calib_left_elbow
  - calib_right_elbow
  - calib_left_hip
  - calib_right_hip
  - calib_left_knee
  - calib_right_knee
  - calib_waist
  - turntable
motions:
  - kick
  - punch
  - stillmarch
  - aerobics
  - kungfu
  - throw
  - stepflex
  - slowdance
  - walk_cmu
  - jump_cmu
  - basketball_cmu
  - salsa_cmu
runs: [render, model, track, evaluate, report]
ablations:
  no_backward: {backward: "false"}
  no_color: {color: "false"}
  all_at_once: {hierarchical: "false"}
  no_collision_remedy: {collision_remedy: "false"}
  joint_limits: {joint_limits: "true"}
