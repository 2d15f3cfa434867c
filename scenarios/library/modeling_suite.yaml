# The modeling protocol of the default subject (builtin:default avatar) alone: the eight
# one-joint exercises, the waist exercise and the turntable, at the library's full settings
# (8 cameras, 640x480). `sfsat model build` reads the folder `sfsat render --suite modeling`
# writes.
name: modeling
description: "modeling protocol: 8 one-joint exercises, the waist exercise and the turntable"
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
runs: [render, model, evaluate]
