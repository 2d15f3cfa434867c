# A scenario whose name and description hold bytes that are not UTF-8 (0xff, 0xfe).
name: "non_utf8_ÿ"
description: "not UTF-8: þ"
rig: {num_cameras: 4, width: 80, height: 60}
motion: {type: keyframes, path: ../../scenarios/library/motions/kick.yaml}
num_frames: 2
