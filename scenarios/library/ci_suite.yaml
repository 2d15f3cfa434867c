# A tiny suite for tests and CI: 4 cameras, 160x120, a few frames per sequence.
name: ci
description: "CI: tiny turntable, elbow exercise, KICK and PUNCH (4 cameras, 160x120)"
modeling:
  - ci/turntable_small
  - ci/calib_left_elbow_small
motions:
  - ci/kick_small
  - ci/punch_small
runs: [render, model, track, evaluate]
