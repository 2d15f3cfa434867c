// The hinge axis of an avatar's elbow or knee, at the rest pose.
//
// The project's convention (keyframe scripts, docs/scenarios.md) is that an elbow
// or knee flexes about world x at rest (x = the subject's right): "+x flexes an
// elbow, -x flexes a knee". That is the avatar's hinge axis whenever the limb is at
// least 45 deg away from x, as on the built-in avatars, whose limbs hang down at
// rest (the arms 30 deg out from the body). On an avatar whose limb lies along x at
// rest (arms in a T-pose) x would be a twist about the bone; the axis is then the
// anatomical one, perpendicular to the limb and to the facing direction (+y).
//
// Keyframe scripts rotate elbows and knees in axes aligned with it (x = the hinge
// axis; scenarios/motion/keyframe_script.h), the retargeting puts a clip's elbow
// and knee motion onto it (scenarios/bvh/retarget.h), and the oracle model carries
// it (metrics/oracle), so scripted and retargeted motion are exact hinges of the
// model.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/skeleton/skeleton.h"

namespace sfsat {

// The hinge roles: left_elbow, right_elbow, left_knee, right_knee.
bool IsHingeRole(const std::string& role);

// The canonical child role whose joint ends the segment a hinge moves ("left_elbow" ->
// "left_wrist"), and the role whose joint starts the segment above it ("left_elbow" ->
// "left_shoulder"); "" for other roles.
std::string HingeDistalRole(const std::string& role);
std::string HingeProximalRole(const std::string& role);

// Unit hinge axis of `joint` in world axes at the rest pose (see above). The limb
// direction is that of the segment the joint moves (joint -> distal role joint), else
// of the segment above it; a joint without either gets world x.
Eigen::Vector3d RestHingeAxis(const Skeleton& skeleton, int joint);

// The rotation taking world x onto RestHingeAxis (about the facing direction): the
// axes in which scripts give an elbow's or knee's rotation.
Eigen::Quaterniond RestHingeFrame(const Skeleton& skeleton, int joint);

}  // namespace sfsat
