// BVH (Biovision Hierarchy) motion files: data model, reader, writer, forward
// kinematics, and the export of an sfsat skeleton motion as BVH (gt/motion.bvh).
//
// Conventions of the BVH side (what the files hold, kept as read):
//  - Lengths are in the file's own units; axes are the file's own (usually Y up).
//  - Joints are stored in file order, which is a depth-first pre-order of the
//    hierarchy: parents come first (joints[i].parent < i, the root has -1), and
//    End Sites are joints with is_end_site = true and no channels.
//  - A frame holds every channel value of every joint in file order; rotation
//    channels are in degrees.
//  - A joint's local transform is T(offset + position channels) * R, where R is
//    the product of its rotation channels in the order they are listed (for
//    "Zrotation Xrotation Yrotation": R = Rz * Rx * Ry). Rotations act on
//    column vectors, right-handed. The rest pose is all channels zero.
//  - world_from_joint[i] = world_from_joint[parent] * local(i).
//
// SkeletonMotionToBvh writes the sfsat world (Z up) as a Y-up BVH, in METRES:
//   (x, y, z)_sfsat -> (x, z, -y)_bvh.
// This is the exact inverse of Blender's default BVH import axes (forward -Z,
// up Y), so Blender shows the subject where sfsat has it, at scale 1.0 (a
// Blender unit is a metre). Tools that expect centimetres need a scale of 100.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/geometry/rigid3.h"
#include "core/skeleton/skeleton.h"
#include "core/util/status.h"

namespace sfsat {

enum class BvhChannel {
  kXposition,
  kYposition,
  kZposition,
  kXrotation,
  kYrotation,
  kZrotation,
};

// "Xposition" etc.; ParseBvhChannel returns false for an unknown name.
const char* BvhChannelName(BvhChannel channel);
bool ParseBvhChannel(const std::string& name, BvhChannel* channel);
bool IsRotationChannel(BvhChannel channel);

struct BvhJoint {
  std::string name;  // End Sites are named "<parent>_end_site"
  int parent = -1;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // file units, parent axes
  std::vector<BvhChannel> channels;
  bool is_end_site = false;
};

struct BvhMotion {
  std::vector<BvhJoint> joints;
  double frame_time_s = 0.0;
  // Channel values per frame, all joints' channels in file order.
  std::vector<std::vector<double>> frames;

  int num_frames() const { return static_cast<int>(frames.size()); }
  int num_channels() const;
  // Index of the joint's first channel in a frame, per joint.
  std::vector<int> ChannelOffsets() const;
  // -1 when absent (first match).
  int FindJoint(const std::string& name) const;
  std::vector<int> Children(int joint) const;
  // Joints that are not End Sites.
  int num_non_end_site_joints() const;
};

// Deepest joint nesting a BVH hierarchy may have (the root is at depth 1; human
// rigs with fingers reach about 25). Deeper files are refused before they can
// exhaust the stack of the recursive reader.
inline constexpr int kMaxBvhHierarchyDepth = 256;

// Reads a BVH file. Errors name the file, the line and what was expected. The
// 'Frames:' count must equal the number of frame lines that follow; it is checked
// against them before any frame is stored.
StatusOr<BvhMotion> ReadBvh(const std::string& path);
// Same, from text already in memory; `source_name` is used in messages.
StatusOr<BvhMotion> ParseBvh(const std::string& text, const std::string& source_name);

// Writes a BVH file (tab-indented, channel values with 8 decimals). The joints
// must be in depth-first pre-order with parents first and every frame must hold
// num_channels() values; otherwise an error names what is wrong.
Status WriteBvh(const std::string& path, const BvhMotion& motion);
StatusOr<std::string> FormatBvh(const BvhMotion& motion);

// Rotation of the ordered Euler channels of one joint (degrees, file order).
Eigen::Quaterniond BvhRotationFromChannels(const std::vector<BvhChannel>& channels,
                                           const double* values);
// Local rotation and translation (offset + position channels) of a joint at a
// frame. frame = -1 gives the rest pose (all channels zero).
Eigen::Quaterniond BvhLocalRotation(const BvhMotion& motion, int joint, int frame);
Eigen::Vector3d BvhLocalTranslation(const BvhMotion& motion, int joint, int frame);
// world_from_joint of every joint (End Sites included), file units and axes.
// frame = -1 gives the rest pose.
std::vector<Rigid3d> BvhWorldFromJoint(const BvhMotion& motion, int frame);

// Euler angles (radians) of a rotation for three distinct axes applied in the
// given order: R = R_axes[0](a0) * R_axes[1](a1) * R_axes[2](a2), axes 0=x 1=y
// 2=z. The middle angle is in [-pi/2, pi/2]; at gimbal lock a2 = 0.
Eigen::Vector3d EulerAnglesFromRotation(const Eigen::Matrix3d& rotation, const int axes[3]);

// The rotation that maps sfsat world axes (Z up) to BVH axes (Y up):
// (x, y, z) -> (x, z, -y).
Eigen::Matrix3d BvhYUpFromSfsatZUp();

// The motion of an sfsat skeleton as a Y-up BVH in metres (see the header
// comment). Every joint keeps its name (whitespace replaced by '_'); the root has
// channels "Xposition Yposition Zposition Zrotation Xrotation Yrotation" with an
// OFFSET of zero (the position channels are the root's world position), the others
// "Zrotation Xrotation Yrotation"; leaves get an End Site along their parent bone.
// BVH joint frames are world-aligned at rest: the skeleton's non-identity rest
// rotations are folded in, so the BVH plays the same world motion (joint world
// positions equal Skeleton::WorldFromJoint, converted). Euler angles are unwrapped
// from frame to frame so curves have no 360-degree jumps.
StatusOr<BvhMotion> SkeletonMotionToBvh(const Skeleton& skeleton,
                                        const std::vector<SkeletonPose>& poses, double fps);

}  // namespace sfsat
