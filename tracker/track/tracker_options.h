// Options of the sequence tracker (tracker/track/sequence_tracker.h), one group per
// stage of the work (docs/tracking.md, "Per frame"): model preparation, the first
// frame's initialisation, prediction, SFS, the backward term's CSPs, the alignment
// and its hierarchy and refinement, the twist search, the collision remedy, the pose
// priors, and the threads. Every switch of the method is a field, so each ablation
// is a configuration change.
//
// Each struct lists its fields once (VisitFields, core/io/option_fields.h); that list
// is the JSON / YAML binding of `sfsat track` (OptionsToJson, OptionsFromJson: the
// dotted keys of --set and --config) and the options table of docs/tracking.md
// (`sfsat track --options-table`).
#pragma once

#include <array>
#include <optional>
#include <utility>
#include <vector>

#include "core/util/status.h"
#include "tracker/align/alignment_stages.h"
#include "tracker/align/articulated_alignment.h"
#include "tracker/align/pose_priors.h"
#include "tracker/sfs/frame_hull.h"
#include "tracker/track/csp_segmentation.h"
#include "tracker/track/limb_twist_search.h"
#include "tracker/track/part_collisions.h"

namespace sfsat {

// The model, once before the first frame.
struct ModelPreparationOptions {
  // Model points are thinned to about one per cell of this size (per part, a voxel
  // grid keeps the point nearest each cell's centre). Fewer points are faster; the
  // forward term needs enough to cover every part. 0 keeps all.
  double point_spacing_m = 0.02;
  // Model points closer than this to any joint centre are left out of the
  // alignment: around a joint the skin blends between the two parts, so neither
  // part's rigid motion fits it. Larger leaves out more of the short parts; 0
  // keeps them.
  double joint_clearance_m = 0.08;

  Status Check() const;

  template <typename Visitor>
  static void VisitFields(Visitor& v) {
    v.Field("point_spacing_m", &ModelPreparationOptions::point_spacing_m, "m",
            "model points are thinned to about one per cell of this size (per part): fewer "
            "are faster, the forward term needs enough on every part; 0 keeps all");
    v.Field("joint_clearance_m", &ModelPreparationOptions::joint_clearance_m, "m",
            "model points this close to a joint centre are left out (the skin blends between "
            "the two parts there); 0 keeps them");
  }
};

// The state of the first frame.
struct InitialisationOptions {
  // Move the model, at its reference pose, to the first frame's hull centroid and
  // pick its yaw among torso_search_yaw_steps candidates by the forward error
  // (false: start from the reference pose as it is).
  bool torso_search = true;
  // Candidate yaws over 360 degrees: more candidates cost proportionally more and
  // miss a narrower basin less.
  int torso_search_yaw_steps = 12;
  // The first frame is aligned from this many torso search yaws (at least 90 deg
  // apart: TorsoPoseHypotheses) and the alignment with the lowest cost per
  // residual is kept; 1 aligns from the best yaw only.
  int torso_hypotheses = 2;
  // A state vector to start from instead of the search (sfsat track --init).
  std::optional<std::vector<double>> state;
  // Where `state` comes from, recorded with the results: "" (no state), "file"
  // (--init FILE) or "oracle" (--init oracle: the sequence's ground truth,
  // computed by the harness outside the tracker; an ablation, not a result of
  // the method).
  std::string state_source;

  Status Check() const;

  template <typename Visitor>
  static void VisitFields(Visitor& v) {
    v.Field("torso_search", &InitialisationOptions::torso_search, "",
            "place the model at the first frame's hull centroid and pick its yaw by the forward "
            "error (false: the reference pose as it is)");
    v.Field("torso_search_yaw_steps", &InitialisationOptions::torso_search_yaw_steps, "",
            "candidate yaws over 360 degrees");
    v.Field("torso_hypotheses", &InitialisationOptions::torso_hypotheses, "",
            "yaws of the torso search (at least 90 degrees apart) whose first-frame alignments "
            "are compared by cost per residual: the silhouettes hardly tell front from back");
    v.Field("state", &InitialisationOptions::state, "rad, m",
            "a state vector to start from instead of the search (`--init FILE`)");
    v.Field("state_source", &InitialisationOptions::state_source, "",
            "where `state` comes from: file (`--init FILE`) or oracle (`--init oracle`: the "
            "ground truth, an ablation); empty without a state");
  }
};

// Each later frame's starting state.
enum class PosePrediction {
  kPrevious,          // the previous frame's state
  kConstantVelocity,  // previous + (previous - the one before)
};
constexpr std::array<std::pair<PosePrediction, const char*>, 2> EnumNames(PosePrediction) {
  return {{{PosePrediction::kPrevious, "previous"},
           {PosePrediction::kConstantVelocity, "constant_velocity"}}};
}

// The backward term's CSPs (Cheung et al. Part II §3.2).
struct BackwardTermOptions {
  // At most this many CSPs (an even subsample, in edge order) enter the backward
  // term; fewer are faster and constrain the pose less. 0 uses all.
  int max_csps = 2000;
  // CSPs are searched on at most this many bounding edges (an even subsample, in
  // edge order); the search along each edge is the costly part of the CSPs. 0
  // searches every edge. Each edge gives at most one CSP.
  int max_edges = 0;
  // Which part each CSP belongs to, by the nearest model point at the predicted pose.
  CspSegmentationOptions segmentation;

  Status Check() const;

  template <typename Visitor>
  static void VisitFields(Visitor& v) {
    v.Field("max_csps", &BackwardTermOptions::max_csps, "",
            "at most this many CSPs (an even subsample in edge order) enter the backward term; "
            "0: all");
    v.Field("max_edges", &BackwardTermOptions::max_edges, "",
            "CSPs are searched on at most this many bounding edges (an even subsample in edge "
            "order; each edge gives at most one CSP); 0: every edge");
    v.Group("segmentation", &BackwardTermOptions::segmentation);
  }
};

// The hierarchical alignment: the torso, then each limb (Cheung et al. Part II §3.3).
struct HierarchyOptions {
  // Hierarchical as in the paper, or all DOFs at once.
  bool enabled = true;
  // The limb stages one after another (kSequential, the paper) or each from the
  // post-torso state (kIndependent), which lets them run in parallel with the
  // same result for any number of threads (tracker/align/alignment_stages.h).
  LimbStageOrder limb_stages = LimbStageOrder::kIndependent;
  // alignment.outer_visibility_change for the limb stages only (the torso stage
  // and the refinement keep alignment's); negative uses alignment's.
  double limb_outer_visibility_change = -1.0;

  Status Check() const;

  template <typename Visitor>
  static void VisitFields(Visitor& v) {
    v.Field("enabled", &HierarchyOptions::enabled, "",
            "the torso first, then each limb (false: all DOFs at once; `--all-at-once`)");
    v.Field("limb_stages", &HierarchyOptions::limb_stages, "",
            "the limb stages one after another (the paper) or each from the post-torso state, "
            "in parallel with the same result for any number of threads");
    v.Field("limb_outer_visibility_change", &HierarchyOptions::limb_outer_visibility_change, "",
            "`alignment.outer_visibility_change` for the limb stages only; negative: "
            "alignment's");
  }
};

// One joint LM run over all DOFs after the hierarchical stages: the stages fix the
// torso before the limbs are right, and the joint refinement removes that coupling
// error.
struct RefinementOptions {
  bool enabled = true;
  // Visibility refreshes (LM runs) of the refinement; 0 uses
  // alignment.max_outer_iterations. It starts from the stages' result, so its
  // visibility changes little and one refresh saves time without a worse pose.
  int max_outer_iterations = 1;
  // LM iterations per run of the refinement; 0 uses alignment.max_lm_iterations.
  int max_lm_iterations = 0;

  Status Check() const;

  template <typename Visitor>
  static void VisitFields(Visitor& v) {
    v.Field("enabled", &RefinementOptions::enabled, "",
            "after the hierarchical stages, one joint LM run over all DOFs (removes the coupling "
            "error of fixing the torso first)");
    v.Field("max_outer_iterations", &RefinementOptions::max_outer_iterations, "",
            "visibility refreshes (LM runs) of that refinement; 0: "
            "`alignment.max_outer_iterations`");
    v.Field("max_lm_iterations", &RefinementOptions::max_lm_iterations, "",
            "LM iterations per run of that refinement; 0: `alignment.max_lm_iterations`");
  }
};

// When every re-initialisation of a colliding frame still collides.
enum class RemedyFailure {
  kPrevious,  // keep the previous frame's angles of the limbs involved (the paper)
  kAligned,   // keep this frame's aligned state
};
constexpr std::array<std::pair<RemedyFailure, const char*>, 2> EnumNames(RemedyFailure) {
  return {{{RemedyFailure::kPrevious, "previous"}, {RemedyFailure::kAligned, "aligned"}}};
}

// The local minima remedy (Cheung et al. Part II §3.3.3): a frame whose parts
// collide is re-aligned from perturbed starts.
struct RemedyOptions {
  bool enabled = true;
  PartCollisionOptions collisions;
  // Perturbed re-initialisations per colliding frame: more find a way out more
  // often at the cost of one alignment each.
  int attempts = 3;
  // Standard deviation of the perturbation of each DOF: larger escapes deeper
  // minima and lands farther from the right pose.
  double perturbation_rad = 0.15;
  // A collision that survives every attempt mostly comes from a wrong torso (the
  // rigid torso cannot bend with the spine); keeping the previous angles then
  // freezes a fast limb and can lose it for several frames, keeping the aligned
  // state loses nothing. Either way the frame is flagged failed.
  RemedyFailure failure = RemedyFailure::kAligned;
  unsigned seed = 1;  // of the perturbations

  Status Check() const;

  template <typename Visitor>
  static void VisitFields(Visitor& v) {
    v.Field("enabled", &RemedyOptions::enabled, "",
            "the local minima remedy: a frame whose parts collide is re-aligned from perturbed "
            "starts (`--no-remedy`)");
    v.Group("collisions", &RemedyOptions::collisions);
    v.Field("attempts", &RemedyOptions::attempts, "", "perturbed re-initialisations per frame");
    v.Field("perturbation_rad", &RemedyOptions::perturbation_rad, "rad",
            "standard deviation of the perturbation per DOF");
    v.Field("failure", &RemedyOptions::failure, "",
            "when every attempt still collides: keep the previous frame's angles of those limbs "
            "(the paper's rule, which can freeze and lose a fast limb) or this frame's aligned "
            "state; the frame is flagged failed either way");
    v.Field("seed", &RemedyOptions::seed, "", "seed of the perturbations");
  }
};

// The tracker's own threads. Ceres (alignment.num_threads) and SFS (sfs.*.num_threads)
// have their own. Results do not depend on any of them.
struct ParallelismOptions {
  // Threads of the independent limb stages and of the twist search's candidates.
  int num_threads = 2;
  // Read and prepare frame t+1 (images, masks, SFS, CSPs, packing: nothing that
  // depends on the pose) on a second thread while frame t is aligned.
  bool pipeline_frames = true;

  Status Check() const;

  template <typename Visitor>
  static void VisitFields(Visitor& v) {
    v.Field("num_threads", &ParallelismOptions::num_threads, "",
            "threads of the independent limb stages and the twist search's candidates");
    v.Field("pipeline_frames", &ParallelismOptions::pipeline_frames, "",
            "read and prepare frame t+1 (images, masks, SFS, CSPs) on a second thread while "
            "frame t is aligned");
  }
};

struct TrackerOptions {
  ModelPreparationOptions model;
  InitialisationOptions initialisation;
  PosePrediction prediction = PosePrediction::kConstantVelocity;
  // Image preparation and SFS of each run-time frame (CSPs for the backward term).
  // Tracking needs far fewer CSPs than a model frame: every 4th silhouette boundary
  // pixel casts a bounding edge, and the hull that decides CSP visibility has 1 cm
  // voxels; the other values are the SFS stages' own defaults.
  HullPipelineOptions sfs = HullPipelineOptions::AtResolution(0.01, 4);
  BackwardTermOptions backward;
  ArticulatedAlignmentOptions alignment;
  HierarchyOptions hierarchy;
  RefinementOptions refinement;
  // Beyond the paper, on by default: a frame where the search changes a limb is
  // flagged re-initialised (tracker/track/limb_twist_search.h).
  LimbTwistSearchOptions twist_search;
  RemedyOptions remedy;
  // Beyond the paper, each off by default.
  PosePriorOptions priors;
  ParallelismOptions parallelism;

  Status Check() const;

  // In the order of a frame's work.
  template <typename Visitor>
  static void VisitFields(Visitor& v) {
    v.Group("model", &TrackerOptions::model);
    v.Group("initialisation", &TrackerOptions::initialisation);
    v.Field("prediction", &TrackerOptions::prediction, "",
            "each later frame starts from the previous state, or from the previous state plus "
            "the last frame's motion");
    v.Group("sfs", &TrackerOptions::sfs);
    v.Group("backward", &TrackerOptions::backward);
    v.Group("alignment", &TrackerOptions::alignment);
    v.Group("hierarchy", &TrackerOptions::hierarchy);
    v.Group("refinement", &TrackerOptions::refinement);
    v.Group("twist_search", &TrackerOptions::twist_search);
    v.Group("remedy", &TrackerOptions::remedy);
    v.Group("priors", &TrackerOptions::priors);
    v.Group("parallelism", &TrackerOptions::parallelism);
  }
};

}  // namespace sfsat
