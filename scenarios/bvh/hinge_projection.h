// Putting a limb's two-segment pose onto a hinge (swing-twist onto the avatar's
// anatomy, used by the retargeting for elbows and knees).
//
// A limb: the upper segment (upper arm, thigh) turned by the world rotation change
// U since rest, the lower segment (forearm, shin) by L. At rest the upper segment
// points along u0, the lower along f0, and the hinge between them turns about the
// unit axis a (all rest world axes; the axis is fixed in the upper segment). A
// hinge can only give L = U' * R(a, phi). The projection keeps both bone
// directions of the given pose, U u0 and L f0:
//  - the upper segment is twisted about its own bone, U' = U * R(u0, -tau), so that
//    the hinge axis is where it must be for the lower bone to be reachable by
//    flexion: the lower bone in the upper segment's rest frame, g = U^-1 L f0, must
//    lie on the cone of directions that R(a, phi) f0 sweeps;
//  - of the two twists that do so, the one whose flexion has the hinge's sign
//    (flexion_sign: +1 for an elbow, -1 for a knee, as scripts flex them; 0 for
//    none) is taken, a hyperextension only when both are; between equals the
//    smaller |tau| (the given upper segment's twist changes least);
//  - phi is the flexion that then takes f0 onto the lower bone;
//  - near a straight limb (bones within 15 deg) the twist is ill-conditioned and
//    fades out smoothly (none below 3 deg): the lower bone is then met as closely
//    as the hinge allows, within the small bend.
// What the hinge cannot represent is left over: the lower segment's twist about its
// own bone, and a bone direction off the cone when none can be reached (the closest
// direction on it is taken then).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sfsat {

struct HingeProjection {
  Eigen::Quaterniond upper;      // U'
  Eigen::Quaterniond lower;      // L' = U' * R(a, phi)
  double flexion_rad = 0.0;      // phi, right-handed about a
  double upper_twist_rad = 0.0;  // tau: the twist moved into the upper segment
  // Geodesic angle between L' and the given L (radians): the lower segment's twist
  // and any unreachable direction.
  double residual_rad = 0.0;
  // Angle between L' f0 and the given lower bone direction (radians); 0 when reachable.
  double direction_error_rad = 0.0;
};

// u0, f0 and a are unit vectors; u0 and a must not be parallel.
HingeProjection ProjectOntoHinge(const Eigen::Quaterniond& upper, const Eigen::Quaterniond& lower,
                                 const Eigen::Vector3d& u0, const Eigen::Vector3d& f0,
                                 const Eigen::Vector3d& a, int flexion_sign = 0);

}  // namespace sfsat
