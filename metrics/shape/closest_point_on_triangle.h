// Exact closest point on a triangle to a query point (Ericson, Real-Time
// Collision Detection, 2005, §5.1.5): classify the query against the Voronoi
// regions of the triangle's vertices, edges and face, and project onto the one
// it falls in. Works for any triangle; a degenerate (zero-area) triangle is
// treated as the union of its three edges. Units are whatever the inputs use.
#pragma once

#include <Eigen/Core>

namespace sfsat {

struct TrianglePoint {
  Eigen::Vector3d point;        // the closest point, = u*a + v*b + w*c
  Eigen::Vector3d barycentric;  // (u, v, w), non-negative, sum 1
};

TrianglePoint ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                     const Eigen::Vector3d& b, const Eigen::Vector3d& c);

// Closest point on the segment [a, b]; t in [0, 1] is the parameter (a + t (b - a)).
Eigen::Vector3d ClosestPointOnSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                      const Eigen::Vector3d& b, double* t);

}  // namespace sfsat
