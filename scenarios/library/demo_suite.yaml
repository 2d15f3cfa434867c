# The suite behind `sfsat demo`: the turntable (reference pose for the model) and KICK,
# 8 cameras at 320x240 so it runs in minutes on two cores.
name: demo
description: "demo: turntable + KICK (60 frames), 8 cameras, 320x240"
modeling:
  - turntable
motions:
  - kick
runs: [render, model, track, evaluate, report]
overrides:
  num_cameras: 8
  width: 320
  height: 240
