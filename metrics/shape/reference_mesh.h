// The reference surface of one frame of a sequence, from its gt/ folder.
//
// The renderer writes gt/mesh_reference.ply (the avatar at the sequence's
// reference pose, with per-vertex color and part label). For a frame that is
// not at the reference pose the posed surface is taken, in order of preference:
//  1. gt/meshes/<frame>.ply (e.g. gt/meshes/000012.ply), the exactly posed
//     (skinned) mesh, same format, when the sequence has it;
//  2. gt/mesh_reference.ply moved part by part with the frame's rigid part
//     motions (gt/part_motions.csv): each vertex follows the part of its label
//     (label 0 follows the torso). This is exact inside every part and
//     approximate near joints, where the skinned surface blends parts; the
//     source says so, so reports can flag it.
#pragma once

#include <array>
#include <string>

#include "core/geometry/rigid3.h"
#include "core/skeleton/body_model.h"
#include "core/util/status.h"
#include "metrics/shape/triangle_mesh.h"

namespace sfsat {

enum class ReferenceMeshSource {
  kPerFrameMesh,       // gt/meshes/<frame>.ply, or a mesh file given explicitly
  kPosedByPartMotion,  // gt/mesh_reference.ply + gt/part_motions.csv (approximate at joints)
};
const char* ReferenceMeshSourceName(ReferenceMeshSource source);

struct ReferenceMesh {
  TriangleMesh mesh;
  ReferenceMeshSource source = ReferenceMeshSource::kPerFrameMesh;
  std::string path;  // the PLY read
};

// Each vertex moved by part_motion[label - 1] (label 0 or out of range: the
// torso's). Needs part labels; fails without them.
StatusOr<TriangleMesh> PoseMeshByPartMotions(const TriangleMesh& reference,
                                             const std::array<Rigid3d, kNumBodyParts>& part_motion);

// The reference surface of `frame` of the sequence in sequence_dir (see above).
// Errors name the files tried.
StatusOr<ReferenceMesh> LoadReferenceMeshForFrame(const std::string& sequence_dir, int frame);

}  // namespace sfsat
