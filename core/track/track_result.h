// The tracking output on disk, format "sfsat-track" version 1 (docs/track_format.md).
//
// The tracker (tracker/track) fills a TrackResult and writes it; metrics reads it
// back and scores it against gt/. Both sides share this one reader/writer, so the
// format cannot drift between them.
//
//   <dir>/track.json           format, version, model and sequence paths, parts, joints,
//                              end sites, torso pivot, DOF layout, model provenance, summary,
//                              "complete": true (written last)
//   <dir>/config.json          the effective tracking options
//   <dir>/state.csv            frame, one column per DOF (names from the DOF layout)
//   <dir>/part_motions.csv     frame,part,qw,qx,qy,qz,tx_m,ty_m,tz_m
//   <dir>/joint_positions.csv  frame,role,x_m,y_m,z_m (joints, then end sites)
//   <dir>/frames.csv           frame,status,costs,iterations,counts,collisions,times
//
// Conventions: metres and radians; world frame Z up; part motions map points of the
// model's reference frame to the current world (x = R X + t); the state is the
// DOF layout of core/model/articulated_model.h. The BVH and overlay images beside
// these files are written by the tracker's app, not here.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/geometry/rigid3.h"
#include "core/model/articulated_model.h"
#include "core/util/status.h"

namespace sfsat {

inline constexpr const char* kTrackFormatName = "sfsat-track";
inline constexpr int kTrackFormatVersion = 1;

enum class TrackFrameStatus {
  kOk,             // aligned, no collision
  kReinitialised,  // a collision was found, the limbs involved re-initialised and re-aligned
  kFailed,         // still colliding or the solve failed: the previous frame's angles kept
};
const char* TrackFrameStatusName(TrackFrameStatus status);  // "ok" / "reinitialised" / "failed"

// One tracked frame.
struct TrackFrameRecord {
  int frame = 0;
  std::vector<double> state;          // num_dof values
  std::vector<Rigid3d> part_motions;  // one per part, model part order
  // One per position role (TrackResult::PositionRoles()): joints (moved by their
  // parent part), then end sites (moved by their part), world metres.
  std::vector<Eigen::Vector3d> joint_positions;
  TrackFrameStatus status = TrackFrameStatus::kOk;
  std::vector<std::string> collisions;  // "left_lower_arm-torso", before any remedy
  double initial_cost = 0;              // Ceres cost (1/2 sum of squares), first LM stage
  double final_cost = 0;                // last LM stage
  int lm_iterations = 0;
  int outer_iterations = 0;
  int num_csps = 0;
  int num_forward_residuals = 0;
  int num_backward_residuals = 0;
  double prepare_ms = 0;  // image preparation
  double sfs_ms = 0;      // hull + bounding edges + CSPs
  double align_ms = 0;    // all alignment stages, any remedy included
  double total_ms = 0;    // end of the previous frame to the end of this one (docs/track_format.md)
};

struct TrackResult {
  std::string model_dir;
  std::string sequence_dir;
  // The model's structure as in its model.json: parts, joints (with their centres
  // and hinge axes in the reference frame), end sites, DOF layout, torso pivot.
  std::vector<ModelPart> parts;
  std::vector<ModelJoint> joints;
  std::vector<ModelEndSite> end_sites;
  std::vector<DofBlock> dof_layout;
  // The point the torso rotates about (reference frame); the torso translation DOFs
  // move it. Metrics scores the torso translation at this point.
  Eigen::Vector3d torso_pivot_in_reference_m = Eigen::Vector3d::Zero();
  nlohmann::json model_provenance;       // copied from the model
  nlohmann::json options;                // effective tracking options (also config.json)
  std::vector<TrackFrameRecord> frames;  // increasing frame numbers

  // Joint roles, then end-site roles: the rows of joint_positions.csv per frame.
  std::vector<std::string> PositionRoles() const;
  // Column names of state.csv after "frame" (docs/track_format.md).
  std::vector<std::string> StateColumnNames() const;
  // Sum of the DOF block sizes.
  int NumDof() const;
  // Index into parts / joints / PositionRoles(), or -1.
  int FindPart(int part_id) const;
  int FindJoint(const std::string& role) const;
  int FindPositionRole(const std::string& role) const;
};

// A TrackResult with the model's structure, pivot and provenance filled in (no
// frames, no options): what the tracker starts from.
TrackResult TrackResultForModel(const ArticulatedModel& model, const std::string& model_dir,
                                const std::string& sequence_dir);

// Writes every file above; track.json last with "complete": true (an existing
// track.json is removed first, so an interrupted overwrite never reads as complete).
// Checks the structure (ArticulatedModel::Validate rules), that there is at least one
// frame, that frame numbers increase, and that every frame has the sizes the
// structure implies, finite values and unit quaternions.
Status WriteTrackResult(const std::string& dir, const TrackResult& result);
// Reads and validates a complete track directory; errors name the file, line and
// column (or JSON field) and what was expected.
StatusOr<TrackResult> ReadTrackResult(const std::string& dir);

}  // namespace sfsat
