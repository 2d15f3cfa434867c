// A small pose graph for the loop closure of a turntable sequence (beyond the
// paper): poses P_i = frame_i_from_reference, node 0 the reference (fixed at
// the identity); each edge measures the relative motion Z = P_to P_from^-1
// between two frames (an alignment of frame `to` to reference frame `from`).
// The poses minimise, by Levenberg-Marquardt (Ceres),
//   sum over edges of |rot(E)|^2 / sigma_rot^2 + |trans(E)|^2 / sigma_trans^2,
//   E = Z^-1 P_to P_from^-1 (the identity when the edge agrees),
// with rot the angle-axis (radians) and trans the translation of E measured at
// `centre` (E moves the centre by trans(E)): rotation and translation errors
// stay decoupled when the world origin is far from the subject.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/geometry/rigid3.h"
#include "core/util/status.h"

namespace sfsat {

struct RelativePoseEdge {
  int from = 0;
  int to = 0;
  Rigid3d to_from_from;  // the measured Z
  double rotation_sigma_rad = 1.0;
  double translation_sigma_m = 1.0;
};

// The error of an edge at the given poses: the rotation angle (radians) and
// the displacement of the centre (metres) of E.
struct RelativePoseError {
  double rotation_rad = 0;
  double translation_m = 0;
};
RelativePoseError EdgeError(const RelativePoseEdge& edge, const std::vector<Rigid3d>& poses,
                            const Eigen::Vector3d& centre_m);

struct PoseGraphOptions {
  int max_iterations = 100;  // Ceres iterations
  Status Check() const;

  template <typename Visitor>
  static void VisitFields(Visitor& v) {
    v.Field("max_iterations", &PoseGraphOptions::max_iterations, "",
            "Ceres iterations of the pose-graph solve");
  }
};

struct PoseGraphSummary {
  double initial_cost = 0;
  double final_cost = 0;
  int num_iterations = 0;
  bool converged = false;
};

// Solves for *poses (in: the start, poses[0] is held fixed; out: the solution).
// Errors: an edge naming a pose out of range, a non-positive sigma, no edges.
StatusOr<PoseGraphSummary> SolvePoseGraph(const std::vector<RelativePoseEdge>& edges,
                                          const Eigen::Vector3d& centre_m,
                                          const PoseGraphOptions& options,
                                          std::vector<Rigid3d>* poses);

}  // namespace sfsat
