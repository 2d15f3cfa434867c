# Joint map for BVH clips on a DAZ-style rig (hip, abdomen, chest, lShldr, lForeArm,
# lThigh, lShin, lFoot, ...; metres, Y up). The feet have no toe joint: each foot
# keeps its rest shape and follows the source foot's rotation. Canonical role -> BVH
# joint.
# The clavicles are left unmapped: they stay rigid with the chest. The tracker's models
# have no clavicle, and a source clavicle that moves carries the shoulders 2-5 cm where no
# model of the paper's class can follow (the representation floor's shoulder error); map
# left_clavicle / right_clavicle to keep the shrug.
description: DAZ-style rig (hip, abdomen, chest, lCollar, lShldr, lForeArm, lHand, lThigh, lShin, lFoot)
units_to_m: 1.0
up_axis: y
rest_pose: zero
joints:
  pelvis: hip
  spine: abdomen
  chest: chest
  neck: neck
  head: head
  left_shoulder: lShldr
  left_elbow: lForeArm
  left_wrist: lHand
  right_shoulder: rShldr
  right_elbow: rForeArm
  right_wrist: rHand
  left_hip: lThigh
  left_knee: lShin
  left_ankle: lFoot
  right_hip: rThigh
  right_knee: rShin
  right_ankle: rFoot
