#include "tracker/track/sequence_tracker.h"

#include <chrono>
#include <limits>
#include <string>

#include "core/io/option_fields.h"
#include "tracker/sfs/frame_hull.h"
#include "tracker/track/collision_remedy.h"
#include "tracker/track/frame_alignment.h"
#include "tracker/track/initial_pose.h"
#include "tracker/track/limb_twist_search.h"
#include "tracker/track/pose_prediction.h"
#include "tracker/track/tracking_frame.h"

namespace sfsat {
namespace {

using Clock = std::chrono::steady_clock;
double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// The record of a frame as prepared: its index, preparation times and CSPs.
TrackFrameRecord PreparedFrameRecord(int frame_index, const TrackingFrame& frame) {
  TrackFrameRecord record;
  record.frame = frame_index;
  record.prepare_ms = frame.prepare_ms;
  record.sfs_ms = frame.sfs_ms;
  record.num_csps = static_cast<int>(frame.csps.points.size());
  return record;
}

// The align step: the frame's alignment from the prediction in *state, its
// costs, iterations and residual counts into *record.
Status AlignStep(const TrackingModel& model, const TrackerOptions& options,
                 const TrackingFrame& frame, const std::vector<double>& previous,
                 const std::vector<std::vector<int>>& groups, std::vector<double>* state,
                 TrackFrameRecord* record) {
  SFSAT_ASSIGN_OR_RETURN(const ArticulatedAlignmentSummary summary,
                         AlignTrackingFrame(model, options, frame, previous, groups, state));
  record->initial_cost = summary.initial_cost;
  record->final_cost = summary.final_cost;
  record->lm_iterations = summary.num_lm_iterations;
  record->outer_iterations = summary.num_outer_iterations;
  record->num_forward_residuals = summary.num_forward_residual_blocks;
  record->num_backward_residuals = summary.num_backward_residual_blocks;
  return Status::Ok();
}

// The first frame without a given state: aligned from each of the torso search's
// hypotheses (TorsoPoseHypotheses), keeping the alignment with the lowest final
// cost per residual; the iterations of all of them count. Fails with the first
// hypothesis' error when none can be aligned.
Status AlignFromTorsoHypotheses(const TrackingModel& model, const TrackerOptions& options,
                                const TrackingFrame& frame,
                                const std::vector<std::vector<int>>& groups,
                                std::vector<double>* state, TrackFrameRecord* record) {
  const std::vector<std::vector<double>> hypotheses =
      TorsoPoseHypotheses(model, options, frame, options.initialisation.torso_hypotheses);
  double best = std::numeric_limits<double>::infinity();
  int lm_iterations = 0, outer_iterations = 0;
  Status first_error = Status::Ok();
  bool aligned = false;
  for (const std::vector<double>& start : hypotheses) {
    std::vector<double> candidate = start;
    TrackFrameRecord trial = *record;
    // A hypothesis that cannot be aligned (e.g. out of view) loses; only when
    // none can is it an error.
    const Status status = AlignStep(model, options, frame, {}, groups, &candidate, &trial);
    if (!status.ok()) {
      if (first_error.ok()) first_error = status;
      continue;
    }
    aligned = true;
    lm_iterations += trial.lm_iterations;
    outer_iterations += trial.outer_iterations;
    const double residuals =
        std::max(1, trial.num_forward_residuals + trial.num_backward_residuals);
    if (trial.final_cost / residuals < best) {
      best = trial.final_cost / residuals;
      *state = std::move(candidate);
      *record = trial;
    }
  }
  if (!aligned) return first_error;
  record->lm_iterations = lm_iterations;
  record->outer_iterations = outer_iterations;
  return Status::Ok();
}

// The twist search step: the re-alignments' iterations into *record, which is
// flagged re-initialised when a limb changed.
Status TwistSearchStep(const TrackingModel& model, const TrackerOptions& options,
                       const TrackingFrame& frame, const std::vector<double>& previous,
                       std::vector<double>* state, TrackFrameRecord* record) {
  SFSAT_ASSIGN_OR_RETURN(const std::vector<TwistSearchOutcome> outcomes,
                         SearchLimbTwists(model, options, frame, previous, state));
  for (const TwistSearchOutcome& outcome : outcomes) {
    record->lm_iterations += outcome.lm_iterations;
    record->outer_iterations += outcome.outer_iterations;
    if (outcome.accepted) record->status = TrackFrameStatus::kReinitialised;
  }
  return Status::Ok();
}

}  // namespace

void FillFrameKinematics(const ArticulatedModel& model, const KinematicChain& chain,
                         TrackFrameRecord* record) {
  record->part_motions = PartTransformsRigid3d(chain, record->state);
  record->joint_positions.clear();
  for (const ModelJoint& joint : model.joints) {
    const int child = chain.PartIndex(joint.child_part_id);
    const int parent = chain.parent(child);
    record->joint_positions.push_back(record->part_motions[parent] * joint.position_in_reference_m);
  }
  for (const ModelEndSite& site : model.end_sites) {
    record->joint_positions.push_back(record->part_motions[chain.PartIndex(site.part_id)] *
                                      site.position_in_reference_m);
  }
}

StatusOr<SequenceTracker> SequenceTracker::Create(const ArticulatedModel& model,
                                                  const TrackerOptions& options) {
  SequenceTracker tracker;
  tracker.options_ = options;
  SFSAT_ASSIGN_OR_RETURN(tracker.model_, PrepareTrackingModel(model, options));
  return tracker;
}

StatusOr<ArticulatedAlignmentSummary> SequenceTracker::AlignFrame(
    const CameraRig& rig, const std::vector<cv::Mat>& images_bgr, const std::vector<cv::Mat>& masks,
    std::vector<double>* state) const {
  if (static_cast<int>(state->size()) != model_.chain.num_dof()) {
    return Status::Error("AlignFrame: state has " + std::to_string(state->size()) +
                         " values, the model " + std::to_string(model_.chain.num_dof()));
  }
  SFSAT_ASSIGN_OR_RETURN(const TrackingFrame frame,
                         PrepareTrackingFrame(rig, images_bgr, masks, options_));
  return AlignTrackingFrame(model_, options_, frame, *state,
                            AlignmentGroups(model_.chain, options_), state);
}

StatusOr<TrackResult> SequenceTracker::Track(const SequenceReader& sequence, int first_frame,
                                             int last_frame, const TrackProgress& progress) const {
  const int num_frames = sequence.info().num_frames;
  if (first_frame < 0 || last_frame >= num_frames || first_frame > last_frame) {
    return Status::Error("Track: frames [" + std::to_string(first_frame) + ", " +
                         std::to_string(last_frame) + "] are not within the sequence's [0, " +
                         std::to_string(num_frames - 1) + "]");
  }
  TrackResult result = TrackResultForModel(model_.model, "", "");
  result.options = OptionsToJson(options_);
  const std::vector<std::vector<int>> groups = AlignmentGroups(model_.chain, options_);
  CollisionRemedy remedy(options_);
  PoseHistory history;
  TrackingFrameReader frames(sequence, options_, first_frame, last_frame);
  // A frame's total_ms runs from the end of the previous frame (the start here for
  // the first), so it includes reading and whatever preparation did not overlap.
  auto frame_start = Clock::now();
  for (int f = first_frame; f <= last_frame; ++f) {
    const std::string context = "frame " + std::to_string(f);
    SFSAT_ASSIGN_OR_RETURN(TrackingFrame frame, frames.Next());
    SFSAT_RETURN_IF_ERROR(CheckHullNotEmpty(frame.hull).WithContext(context));
    TrackFrameRecord record = PreparedFrameRecord(f, frame);
    const auto align_start = Clock::now();
    std::vector<double> state;
    const std::vector<double> previous = history.Previous();
    if (history.empty() && !options_.initialisation.state && options_.initialisation.torso_search) {
      SFSAT_RETURN_IF_ERROR(
          AlignFromTorsoHypotheses(model_, options_, frame, groups, &state, &record)
              .WithContext(context));
    } else {
      state = history.empty() ? InitialPose(model_, options_, frame)
                              : PredictPose(history, options_.prediction);
      SFSAT_RETURN_IF_ERROR(AlignStep(model_, options_, frame, previous, groups, &state, &record)
                                .WithContext(context));
    }
    if (options_.twist_search.enabled) {
      SFSAT_RETURN_IF_ERROR(
          TwistSearchStep(model_, options_, frame, previous, &state, &record).WithContext(context));
    }
    remedy.Apply(model_, options_, frame, history, &state, &record);
    record.align_ms = MillisecondsSince(align_start);
    record.total_ms = MillisecondsSince(frame_start);
    frame_start = Clock::now();
    record.state = state;
    FillFrameKinematics(model_.model, model_.chain, &record);
    history.Push(std::move(state));
    result.frames.push_back(std::move(record));
    frames.Recycle(std::move(frame.packed));
    if (progress) progress(f - first_frame + 1, last_frame - first_frame + 1);
  }
  return result;
}

}  // namespace sfsat
