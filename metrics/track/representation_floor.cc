#include "metrics/track/representation_floor.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <cmath>

#include "core/geometry/rotation.h"
#include "core/geometry/swing_twist.h"

namespace sfsat {
namespace {

// Residuals 3k..3k+2: M_part(k)(point_k) - target_k (metres), over the whole state
// as one parameter block. The state is small (22 DOF for the paper's model), so
// one dense block is simpler and as fast as one block per joint.
class PositionTargetsCost {
 public:
  PositionTargetsCost(const KinematicChain* chain, const std::vector<PositionTarget>* targets)
      : chain_(chain), targets_(targets) {}

  template <typename T>
  bool operator()(T const* const* parameters, T* residuals) const {
    std::vector<RigidArray<T>> motions(chain_->num_parts());
    chain_->PartTransforms(parameters[0], motions.data());
    for (size_t k = 0; k < targets_->size(); ++k) {
      const PositionTarget& target = (*targets_)[k];
      const T point[3] = {T(target.point_in_reference_m[0]), T(target.point_in_reference_m[1]),
                          T(target.point_in_reference_m[2])};
      T moved[3];
      TransformPoint(motions[target.part], point, moved);
      for (int i = 0; i < 3; ++i) residuals[3 * k + i] = moved[i] - T(target.target_in_world_m[i]);
    }
    return true;
  }

 private:
  const KinematicChain* chain_;
  const std::vector<PositionTarget>* targets_;
};

double RmsResidual(const KinematicChain& chain, const std::vector<PositionTarget>& targets,
                   const std::vector<double>& state) {
  if (targets.empty()) return 0;
  const std::vector<Rigid3d> motions = PartTransformsRigid3d(chain, state);
  double sum_sq = 0;
  for (const PositionTarget& target : targets) {
    sum_sq += (motions[target.part] * target.point_in_reference_m - target.target_in_world_m)
                  .squaredNorm();
  }
  return std::sqrt(sum_sq / targets.size());
}

}  // namespace

Status RepresentationFloorOptions::Check() const {
  if (max_iterations < 1) return Status::Error("floor.max_iterations: expected at least 1");
  if (!(parameter_tolerance > 0) || !std::isfinite(parameter_tolerance)) {
    return Status::Error("floor.parameter_tolerance: expected a positive number");
  }
  return Status::Ok();
}

FloorFit FitStateToPositions(const KinematicChain& chain,
                             const std::vector<PositionTarget>& targets,
                             const std::vector<double>& initial_state,
                             const RepresentationFloorOptions& options) {
  CHECK_EQ(static_cast<int>(initial_state.size()), chain.num_dof());
  for (const PositionTarget& target : targets) {
    CHECK(target.part >= 0 && target.part < chain.num_parts()) << "part " << target.part;
  }
  FloorFit fit;
  fit.state = initial_state;
  if (targets.empty()) {
    fit.converged = true;
    return fit;
  }
  // Ceres' dynamic autodiff evaluates the state's derivatives in strides of 8.
  auto* cost = new ceres::DynamicAutoDiffCostFunction<PositionTargetsCost, 8>(
      new PositionTargetsCost(&chain, &targets));
  cost->AddParameterBlock(chain.num_dof());
  cost->SetNumResiduals(3 * static_cast<int>(targets.size()));
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, fit.state.data());

  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  solver.parameter_tolerance = options.parameter_tolerance;
  // Zero-residual fits converge quadratically: let the step size, not the relative
  // cost decrease, end them.
  solver.function_tolerance = 1e-16;
  solver.gradient_tolerance = 1e-20;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  fit.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
  fit.converged = summary.termination_type == ceres::CONVERGENCE;
  fit.rms_residual_m = RmsResidual(chain, targets, fit.state);
  return fit;
}

std::vector<PositionRolePoint> PositionRolePoints(const ArticulatedModel& structure) {
  std::vector<PositionRolePoint> points;
  for (const ModelJoint& joint : structure.joints) {
    const int child = structure.FindPart(joint.child_part_id);
    CHECK_GE(child, 0) << joint.role;
    const int parent = structure.FindPart(structure.parts[child].parent_id);
    CHECK_GE(parent, 0) << joint.role;
    points.push_back({parent, joint.position_in_reference_m});
  }
  for (const ModelEndSite& site : structure.end_sites) {
    const int part = structure.FindPart(site.part_id);
    CHECK_GE(part, 0) << site.role;
    points.push_back({part, site.position_in_reference_m});
  }
  return points;
}

std::vector<double> ProjectMotionsOntoState(const ArticulatedModel& structure,
                                            const std::vector<Rigid3d>& part_motions) {
  CHECK_EQ(part_motions.size(), structure.parts.size());
  std::vector<double> state(structure.NumDof(), 0.0);
  const Rigid3d& torso = part_motions[0];
  const Eigen::Vector3d torso_aa = AngleAxisFromQuaternion(torso.rotation);
  const Eigen::Vector3d pivot = structure.torso_pivot_in_reference_m;
  const Eigen::Vector3d torso_t = torso * pivot - pivot;
  for (int k = 0; k < 3; ++k) {
    state[k] = torso_aa[k];
    state[3 + k] = torso_t[k];
  }
  const std::vector<DofBlock> layout = structure.DofLayout();
  for (size_t j = 0; j < structure.joints.size(); ++j) {
    const ModelJoint& joint = structure.joints[j];
    const int child = structure.FindPart(joint.child_part_id);
    const int parent = structure.FindPart(structure.parts[child].parent_id);
    CHECK(child >= 0 && parent >= 0) << joint.role;
    const Eigen::Quaterniond relative =
        (part_motions[parent].rotation.conjugate() * part_motions[child].rotation).normalized();
    const int offset = layout[j + 1].offset;
    if (joint.type == JointType::kHinge) {
      state[offset] = TwistAngleRad(relative, joint.hinge_axis_in_reference.normalized());
    } else {
      const Eigen::Vector3d aa = AngleAxisFromQuaternion(relative);
      for (int k = 0; k < 3; ++k) state[offset + k] = aa[k];
    }
  }
  return state;
}

}  // namespace sfsat
