// All the alignment residuals of one part in one camera as a single Ceres cost
// function with analytic Jacobians: the fast form of the per-point functors of
// tracker/align/alignment_costs.h, which stay as its test oracle.
//
// The residuals are exactly those of SilhouetteCost / ColorCost<kForward>
// (inverse = false: model points X of the part, in the reference frame, moved by
// M_p) or SilhouetteCost / ColorCost<kBackward> (inverse = true: run-time CSPs W,
// in the world, moved by M_p^-1), for every point, in point order:
//   [sqrt(tau) * max(0, d - boundary_offset)]   if use_silhouette
//   [c_r - r, c_g - g, c_b - b]                 if use_color
//
// Why it is faster: the per-point functors rebuild the chain's transform with
// autodiff for every residual. Here M_p and its derivatives with respect to the
// path's DOFs are computed once per evaluation (one Jet pass over the chain); each
// point then costs a 3x3 product per DOF, a 2x3 projection Jacobian and one
// bicubic lookup with derivatives.
//
// Linearize() (for SolveDenseLevenbergMarquardt, tracker/align/
// dense_levenberg_marquardt.h) adds up J^T J and J^T r of all the points without
// forming J: the derivative of a moved point x with respect to path DOF k is
// omega_k x x + v_k, with the twist (omega_k, v_k) of the part's motion, the same
// for every point (R orthogonal: dR_k R^T is skew). So each point adds E^T A E to
// a 6x6 sum, E = d(u, v)/d(twist) (2x6) and A = (d r/d(u, v))^T (d r/d(u, v)) (2x2),
// and the path's J^T J is G^T S G once per evaluation, G = the 6 x path-DOF
// twists: about 100 multiply-adds per point instead of the 600-1000 of writing J
// and forming J^T J from it.
//
// Parameter blocks: the blocks on the part's path, KinematicChain::BlockPath order
// (PathParameterBlocks()). Lifetimes: chain and camera must outlive the cost.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <mutex>
#include <vector>

#include "core/model/articulated_model.h"
#include "tracker/align/dense_levenberg_marquardt.h"
#include "tracker/align/kinematic_chain.h"
#include "tracker/align/packed_camera_image.h"
#include "tracker/sfs/camera_frame.h"

namespace sfsat {

struct PartPointsCostTerms {
  bool use_silhouette = true;
  bool use_color = true;
  double sqrt_tau = 1.0;
  double boundary_offset_px = 0.5;
};

// A part's motion x = R p + t (or its inverse) at the path's parameters, with
// the twist (omega_k, v_k) of each path DOF k: dx/d(theta_k) = omega_k x x + v_k.
struct PartMotionTwists {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 6, 32> twists;  // columns 0..num_dof-1: (omega; v)
  int num_dof = 0;
};

// Shares PartMotionTwists among the costs of one problem: a part's motion depends
// only on its path's parameters, not on the camera, so its 8 forward and 8
// backward costs need the chain's derivative pass once per evaluation, not 16
// times. Thread-safe; a cost recomputes when the parameters differ from the
// cached ones, so the values are the same with or without it.
class PartMotionCache {
 public:
  explicit PartMotionCache(int num_parts) : entries_(2 * static_cast<size_t>(num_parts)) {}

 private:
  friend class PartPointsCost;
  struct Entry {
    std::mutex mutex;
    std::vector<double> key;  // the path's parameters the motion is for
    PartMotionTwists motion;
  };
  std::vector<Entry> entries_;  // part * 2 + inverse
};

class PartPointsCost : public ceres::CostFunction, public LinearizableCost {
 public:
  // Paths with more than kMaxPathDof DOFs are rejected (CHECK); the default body's
  // longest path has 10. A model that passes ArticulatedModel::Validate() has no
  // longer path (kMaxModelPathDof, core/model/articulated_model.h).
  static constexpr int kMaxPathDof = 32;
  static_assert(kMaxPathDof == kMaxModelPathDof,
                "the model reader and the tracker must agree on the longest kinematic chain");

  // points: reference-frame model points (inverse = false) or world CSPs
  // (inverse = true); colors: their RGB in [0, 1], same length (may be empty when
  // the color term is off). packed: the camera's PackCameraImage
  // (tracker/align/packed_camera_image.h) or null; it changes only the speed of
  // the lookups, not their values, and must outlive the cost.
  PartPointsCost(const KinematicChain& chain, int part, const PreparedCamera& camera, bool inverse,
                 std::vector<Eigen::Vector3d> points, std::vector<Eigen::Vector3d> colors,
                 const PartPointsCostTerms& terms, const PackedCameraImage* packed = nullptr);
  // Linearize() takes the part's motion from (and stores it into) the cache,
  // which must outlive the cost; null computes it every time.
  void set_motion_cache(PartMotionCache* cache) { motion_cache_ = cache; }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;
  // LinearizableCost: cost, J^T J and J^T r over the path's DOFs (BlockPath order),
  // equal to those of Evaluate()'s residuals and Jacobians up to rounding.
  bool Linearize(double const* const* parameters, double* cost, double* jtj,
                 double* jtr) const override;

  int num_points() const { return static_cast<int>(points_.size()); }
  int residuals_per_point() const { return residuals_per_point_; }

 private:
  template <int N>
  struct PathMotion;
  template <int N>
  // Without derivatives only rotation and translation are filled (N may be 1).
  PathMotion<N> ComputePathMotion(double const* const* parameters, bool derivatives) const;
  // Residuals and Jacobians, the chain's derivatives in N-slot jets.
  template <int N>
  bool EvaluateWithJets(double const* const* parameters, double* residuals,
                        double** jacobians) const;
  // Residuals only, for the part's motion x = rotation p + translation.
  bool EvaluateResiduals(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation,
                         double* residuals) const;
  template <int N>
  PartMotionTwists ComputeMotionTwists(double const* const* parameters) const;
  PartMotionTwists MotionTwists(double const* const* parameters) const;

  const KinematicChain* chain_;
  int part_;
  const PreparedCamera* camera_;
  const PackedCameraImage* packed_;
  bool inverse_;
  std::vector<Eigen::Vector3d> points_;
  std::vector<Eigen::Vector3d> colors_;
  PartPointsCostTerms terms_;
  int residuals_per_point_ = 0;
  int path_dof_ = 0;
  PartMotionCache* motion_cache_ = nullptr;
};

}  // namespace sfsat
