// MeshSurfaceDistance: exact distance from points to a triangle mesh's surface,
// accelerated by a bounding volume hierarchy over the triangles.
//
// Build once per mesh (O(F log F)), then query the closest surface point of any
// point in O(log F) typical time. Each query is exact: the BVH only prunes
// triangles whose bounding box is farther than the best distance found so far,
// and candidates are scored with ClosestPointOnTriangle. Queries are const and
// thread-safe. The structure owns a copy of the triangle corners, so the mesh
// may be destroyed after Build(). Units: metres (those of the mesh).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/util/status.h"
#include "metrics/shape/triangle_mesh.h"

namespace sfsat {

struct SurfaceHit {
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();      // closest point on the surface
  int triangle = -1;                                      // index into mesh.triangles
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();  // of point_m in that triangle
  double distance_m = 0.0;                                // |query - point_m|
};

class MeshSurfaceDistance {
 public:
  // Fails (with the mesh's Check() message) on an invalid or faceless mesh.
  static StatusOr<MeshSurfaceDistance> Build(const TriangleMesh& mesh);

  // The closest point of the surface to p (exact).
  SurfaceHit Closest(const Eigen::Vector3d& p) const;
  // Same, by exhaustive search over every triangle (the test oracle).
  SurfaceHit ClosestBruteForce(const Eigen::Vector3d& p) const;

  int num_triangles() const { return static_cast<int>(triangle_ids_.size()); }
  int num_nodes() const { return static_cast<int>(nodes_.size()); }

 private:
  struct Node {
    Eigen::Vector3d box_min = Eigen::Vector3d::Zero();
    Eigen::Vector3d box_max = Eigen::Vector3d::Zero();
    int first = 0;  // leaf: first triangle slot; inner node: index of the left child
    int count = 0;  // leaf: number of triangles (> 0); inner node: -(index of the right child)
  };
  int BuildNode(int first, int count, std::vector<Eigen::Vector3d>& centroids);

  std::vector<Node> nodes_;
  // Per slot (leaf order): the corners and the original triangle index.
  std::vector<Eigen::Vector3d> corners_;  // 3 per slot
  std::vector<int> triangle_ids_;
};

}  // namespace sfsat
