# Role map for testdata/avatars/RiggedSimple_blender-reexport.glb (CC BY 4.0,
# "Rigged Simple" (c) Cesium, Khronos glTF sample models, re-exported by Blender).
#
# NOT A HUMANOID: a cylinder about 9.5 units tall skinned to a straight chain of 4
# joints (Root -> Root.001 -> Root.002 -> Root.003) along its axis. It is used for
# skinning tests only. The chain is mapped onto the trunk roles so that tools which
# need a pelvis (placement, centring) work; every vertex belongs to the torso part
# and no limb role is mapped.
pelvis: Root
spine: Root.001
chest: Root.002
neck: Root.003
