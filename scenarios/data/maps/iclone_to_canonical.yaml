# Joint map for BVH clips on an iClone / Character Creator rig (CC_Base_* joints,
# centimetres, Y up), e.g. the CMU database converted by the IClone-CMU-Mocap project.
# That rig's zero pose is no pose (every bone points up); each clip starts with a
# T-pose, which serves as the rest pose. Twist and share bones, fingers and the face
# are left unmapped: retargeting follows world rotations, so they still move the
# mapped joints. Canonical role -> BVH joint.
# The clavicles are left unmapped: they stay rigid with the chest. The tracker's models
# have no clavicle, and a source clavicle that moves carries the shoulders 2-5 cm where no
# model of the paper's class can follow (the representation floor's shoulder error); map
# left_clavicle / right_clavicle to keep the shrug.
description: iClone / Character Creator (CC_Base_*) rig, clips starting with a T-pose
units_to_m: 0.01
up_axis: y
rest_pose: 0
joints:
  pelvis: CC_Base_Hip
  spine: CC_Base_Waist
  chest: CC_Base_Spine02
  neck: CC_Base_NeckTwist01
  head: CC_Base_Head
  left_shoulder: CC_Base_L_Upperarm
  left_elbow: CC_Base_L_Forearm
  left_wrist: CC_Base_L_Hand
  right_shoulder: CC_Base_R_Upperarm
  right_elbow: CC_Base_R_Forearm
  right_wrist: CC_Base_R_Hand
  left_hip: CC_Base_L_Thigh
  left_knee: CC_Base_L_Calf
  left_ankle: CC_Base_L_Foot
  left_toe: CC_Base_L_ToeBase
  right_hip: CC_Base_R_Thigh
  right_knee: CC_Base_R_Calf
  right_ankle: CC_Base_R_Foot
  right_toe: CC_Base_R_ToeBase
