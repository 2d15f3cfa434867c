# The suite behind `sfsat demo`: the modeling protocol (the eight one-joint exercises, the
# waist and the turntable, whose frame 0 is the reference pose of both models) and KICK,
# 8 cameras at 320x240 so it runs in minutes on two cores.
name: demo
description: "demo: modeling protocol + KICK (60 frames), 8 cameras, 320x240"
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
runs: [render, model, track, evaluate, report]
overrides:
  num_cameras: 8
  width: 320
  height: 240
