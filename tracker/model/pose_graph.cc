#include "tracker/model/pose_graph.h"

#include <ceres/ceres.h>

#include <string>

#include "core/geometry/rotation.h"
#include "core/skeleton/forward_kinematics.h"

namespace sfsat {
namespace {

// A pose conjugated to the centre, c_from_c: T(-c) P T(c).
Rigid3d Centred(const Rigid3d& pose, const Eigen::Vector3d& c) {
  return Rigid3d::FromTranslation(-c) * pose * Rigid3d::FromTranslation(c);
}
Rigid3d Uncentred(const Rigid3d& centred, const Eigen::Vector3d& c) {
  return Rigid3d::FromTranslation(c) * centred * Rigid3d::FromTranslation(-c);
}

RigidArray<double> ToArray(const Rigid3d& r) {
  RigidArray<double> a;
  QuaternionToArray(r.rotation.normalized(), a.q);
  for (int i = 0; i < 3; ++i) a.t[i] = r.translation[i];
  return a;
}

// Residual of one edge over two centred poses, each angle-axis (3) + translation (3).
class EdgeCost {
 public:
  EdgeCost(const Rigid3d& measured_centred, double rotation_weight, double translation_weight)
      : inverse_measured_(ToArray(measured_centred.Inverse())),
        rotation_weight_(rotation_weight),
        translation_weight_(translation_weight) {}

  template <typename T>
  bool operator()(const T* from, const T* to, T* residuals) const {
    const RigidArray<T> p_from = RigidFromAngleAxis(from, from + 3);
    const RigidArray<T> p_to = RigidFromAngleAxis(to, to + 3);
    const RigidArray<T> e =
        ComposeRigid(CastRigid<T>(inverse_measured_), ComposeRigid(p_to, InverseRigid(p_from)));
    T aa[3];
    QuaternionToAngleAxis(e.q, aa);
    for (int i = 0; i < 3; ++i) {
      residuals[i] = T(rotation_weight_) * aa[i];
      residuals[3 + i] = T(translation_weight_) * e.t[i];
    }
    return true;
  }

  static ceres::CostFunction* Create(const Rigid3d& measured_centred, double rotation_weight,
                                     double translation_weight) {
    return new ceres::AutoDiffCostFunction<EdgeCost, 6, 6, 6>(
        new EdgeCost(measured_centred, rotation_weight, translation_weight));
  }

 private:
  RigidArray<double> inverse_measured_;
  double rotation_weight_;
  double translation_weight_;
};

}  // namespace

RelativePoseError EdgeError(const RelativePoseEdge& edge, const std::vector<Rigid3d>& poses,
                            const Eigen::Vector3d& centre_m) {
  const Rigid3d e =
      Centred(edge.to_from_from.Inverse() * poses[edge.to] * poses[edge.from].Inverse(), centre_m);
  return {AngleAxisFromQuaternion(e.rotation).norm(), e.translation.norm()};
}

Status PoseGraphOptions::Check() const {
  if (max_iterations < 1) return Status::Error("max_iterations: expected >= 1");
  return Status::Ok();
}

StatusOr<PoseGraphSummary> SolvePoseGraph(const std::vector<RelativePoseEdge>& edges,
                                          const Eigen::Vector3d& centre_m,
                                          const PoseGraphOptions& options,
                                          std::vector<Rigid3d>* poses) {
  SFSAT_RETURN_IF_ERROR(options.Check().WithContext("pose graph options"));
  if (edges.empty()) return Status::Error("SolvePoseGraph: no edges");
  const int n = static_cast<int>(poses->size());
  for (size_t i = 0; i < edges.size(); ++i) {
    const RelativePoseEdge& e = edges[i];
    const std::string where = "SolvePoseGraph: edges[" + std::to_string(i) + "]";
    if (e.from < 0 || e.from >= n || e.to < 0 || e.to >= n || e.from == e.to) {
      return Status::Error(where + ": poses " + std::to_string(e.from) + " -> " +
                           std::to_string(e.to) + " (expected two different poses in [0, " +
                           std::to_string(n) + "))");
    }
    if (!(e.rotation_sigma_rad > 0) || !(e.translation_sigma_m > 0)) {
      return Status::Error(where + ": sigmas must be > 0");
    }
  }
  // Centred poses as angle-axis + translation; pose 0 is the identity.
  std::vector<std::array<double, 6>> values(n);
  for (int i = 0; i < n; ++i) {
    const Rigid3d c = Centred((*poses)[i], centre_m);
    const Eigen::Vector3d aa = AngleAxisFromQuaternion(c.rotation);
    values[i] = {aa.x(), aa.y(), aa.z(), c.translation.x(), c.translation.y(), c.translation.z()};
  }
  values[0] = {0, 0, 0, 0, 0, 0};
  ceres::Problem problem;
  for (const RelativePoseEdge& e : edges) {
    problem.AddResidualBlock(
        EdgeCost::Create(Centred(e.to_from_from, centre_m), 1.0 / e.rotation_sigma_rad,
                         1.0 / e.translation_sigma_m),
        nullptr, values[e.from].data(), values[e.to].data());
  }
  problem.SetParameterBlockConstant(values[0].data());
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver.max_num_iterations = options.max_iterations;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary report;
  ceres::Solve(solver, &problem, &report);
  PoseGraphSummary summary;
  summary.initial_cost = report.initial_cost;
  summary.final_cost = report.final_cost;
  summary.num_iterations = static_cast<int>(report.iterations.size()) - 1;
  summary.converged = report.termination_type == ceres::CONVERGENCE;
  for (int i = 1; i < n; ++i) {
    const std::array<double, 6>& v = values[i];
    const Rigid3d c(QuaternionFromAngleAxis(Eigen::Vector3d(v[0], v[1], v[2])),
                    Eigen::Vector3d(v[3], v[4], v[5]));
    (*poses)[i] = Uncentred(c, centre_m);
  }
  (*poses)[0] = Rigid3d::Identity();
  return summary;
}

}  // namespace sfsat
