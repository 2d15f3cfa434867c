# Role map for testdata/avatars/RobotExpressive.glb (CC0, Quaternius / Don McCurdy).
# Canonical role (core/skeleton/body_model.h) -> the file's joint (node) name.
#
# Rig notes (node names from the file; positions after loading, Z up):
#  - "Bone" is a root-motion joint on the floor; "Body" is the hip block that carries
#    the spine chain (Hips -> Abdomen -> Torso -> Neck -> Head) and both legs, so it
#    is the pelvis. "Hips" is the lowest spine joint (kept in the torso).
#  - The hands have three palm joints at the wrist (Palm1/2/3); Palm2 (middle) is
#    the wrist.
#  - The feet are IK-driven: Foot.L / Foot.R are children of the root "Bone", not of
#    the shins, so a knee rotation does not move the foot. They are mapped to the
#    ankles (their joint sits at the ankle, on the floor); the feet therefore belong
#    to the torso part, not to the shins. There is no toe joint.
#  - PoleTarget.L / .R are IK pole targets and have no role.
pelvis: Body
spine: Abdomen
chest: Torso
neck: Neck
head: Head
left_clavicle: Shoulder.L
left_shoulder: UpperArm.L
left_elbow: LowerArm.L
left_wrist: Palm2.L
right_clavicle: Shoulder.R
right_shoulder: UpperArm.R
right_elbow: LowerArm.R
right_wrist: Palm2.R
left_hip: UpperLeg.L
left_knee: LowerLeg.L
left_ankle: Foot.L
left_toe: ~
right_hip: UpperLeg.R
right_knee: LowerLeg.R
right_ankle: Foot.R
right_toe: ~
