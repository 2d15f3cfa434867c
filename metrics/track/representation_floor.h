// The representation floor: the closest the model's own DOF come to the truth.
//
// A tracker can only report states of its model (the DOF layout of
// core/model/articulated_model.h, posed by core/model/kinematic_chain.h). Where the
// true motion leaves that class (a real elbow that does not turn about one fixed
// axis, a forearm that twists), even a perfect tracker has an error. The floor
// measures it: per frame, the state whose position roles (joints moved by their
// parent part, end sites moved by their part) come closest in least squares to the
// true positions of those roles (gt/poses.csv). Scored like a tracker's output
// (metrics/track/track_evaluation.h), it shows which error the model class forces
// and which the tracker adds.
//
// The solve starts from the truth's rotations projected onto the DOF
// (ProjectMotionsOntoState: the torso's angle-axis and pivot translation, the
// angle-axis of each ball joint's true relative rotation, the twist of each hinge
// joint's true relative rotation about its hinge axis), so it starts in the right
// basin; Levenberg-Marquardt (Ceres, dense QR, automatic derivatives through the
// kinematic chain) then moves as far as the positions ask. A motion the model can
// represent fits with zero residual. Units: metres and radians.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/geometry/rigid3.h"
#include "core/model/articulated_model.h"
#include "core/model/kinematic_chain.h"
#include "core/util/status.h"

namespace sfsat {

struct RepresentationFloorOptions {
  // Levenberg-Marquardt iterations per frame (50). From the projected truth a few
  // suffice; a frame that reaches the limit is counted as not converged.
  int max_iterations = 50;
  // Stop when a step changes no state value by more than this, relative to the
  // state's norm (1e-12). Smaller costs iterations and gains nothing measurable.
  double parameter_tolerance = 1e-12;

  Status Check() const;  // messages name the field ("floor.max_iterations: ...")
};

// One position role of the model and where the truth has it.
struct PositionTarget {
  int part = 0;  // index into the model's parts (the part that moves the point)
  Eigen::Vector3d point_in_reference_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d target_in_world_m = Eigen::Vector3d::Zero();
};

struct FloorFit {
  std::vector<double> state;  // num_dof values
  int iterations = 0;
  bool converged = false;     // the solver met its tolerances within max_iterations
  double rms_residual_m = 0;  // over the targets, at the returned state
};

// Where a position role sits on the model: the part that moves it (index into the
// parts) and the point in the reference frame.
struct PositionRolePoint {
  int part = 0;
  Eigen::Vector3d point_in_reference_m = Eigen::Vector3d::Zero();
};
// The position roles of `structure` in TrackResult::PositionRoles() order: joints
// (moved by their parent part), then end sites (moved by their part). CHECKs that
// the parts exist.
std::vector<PositionRolePoint> PositionRolePoints(const ArticulatedModel& structure);

// The state minimising sum_k |M_part(k)(point_k) - target_k|^2, from initial_state
// (num_dof values). CHECKs the sizes and part indices.
FloorFit FitStateToPositions(const KinematicChain& chain,
                             const std::vector<PositionTarget>& targets,
                             const std::vector<double>& initial_state,
                             const RepresentationFloorOptions& options);

// The state nearest part motions M_p (index = part order of `structure`, the model's
// parts, joints and torso pivot) as described above. A motion the model can
// represent comes back as its own state (angles in canonical form).
std::vector<double> ProjectMotionsOntoState(const ArticulatedModel& structure,
                                            const std::vector<Rigid3d>& part_motions);

}  // namespace sfsat
