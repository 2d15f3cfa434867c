# Joint map for the CMU mocap database BVH skeleton (31 joints, the
# "MotionBuilder-friendly" conversion: Hips, LHipJoint, LeftHip, LeftKnee, ...), e.g.
# testdata/mocap/cmu_131_01_start_walk_stop.bvh. Canonical role -> BVH joint.
# Unmapped BVH joints (LHipJoint, RHipJoint, Chest, Neck, lhand, fingers, thumbs)
# still move the mapped ones: retargeting follows world rotations.
# The clavicles are left unmapped: they stay rigid with the chest. The tracker's models
# have no clavicle, and a source clavicle that moves carries the shoulders 2-5 cm where no
# model of the paper's class can follow (the representation floor's shoulder error); map
# left_clavicle / right_clavicle to keep the shrug.
description: CMU Graphics Lab Motion Capture Database skeleton (mocap.cs.cmu.edu)
units_to_m: 0.05644   # one CMU length unit in metres
up_axis: y
joints:
  pelvis: Hips
  spine: lowerback
  chest: Chest2
  neck: lowerneck
  head: Head
  left_shoulder: LeftShoulder
  left_elbow: LeftElbow
  left_wrist: LeftWrist
  right_shoulder: RightShoulder
  right_elbow: RightElbow
  right_wrist: RightWrist
  left_hip: LeftHip
  left_knee: LeftKnee
  left_ankle: LeftAnkle
  left_toe: LeftToe
  right_hip: RightHip
  right_knee: RightKnee
  right_ankle: RightAnkle
  right_toe: RightToe
