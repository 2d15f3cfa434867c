#include "metrics/track/true_state.h"

#include <algorithm>
#include <filesystem>

#include "core/skeleton/body_model.h"
#include "metrics/track/representation_floor.h"
#include "metrics/track/track_evaluation.h"

namespace sfsat {

namespace fs = std::filesystem;

Rigid3d TruePartMotionSource::Motion(const GroundTruth& gt, const std::vector<ModelPart>& parts,
                                     int p, int frame) const {
  const Rigid3d& now = segment_motions[p].empty() ? gt.frames[frame].part_motion[parts[p].id - 1]
                                                  : segment_motions[p][frame];
  return now * reference_inverse[p];
}

StatusOr<TruePartMotionSource> ResolveTruePartMotions(
    const std::vector<ModelPart>& parts, const GroundTruth& gt,
    const std::vector<std::pair<int, Rigid3d>>& reference_motions, const std::string& label) {
  TruePartMotionSource source;
  source.segment_motions.resize(parts.size());
  for (size_t p = 0; p < parts.size(); ++p) {
    const ModelPart& part = parts[p];
    const std::string segment_role = TrunkSegmentRole(part.name);
    if (!segment_role.empty()) {
      StatusOr<std::vector<Rigid3d>> segment = JointRoleMotions(gt, segment_role);
      if (!segment.ok()) return segment.status().WithContext(label + " '" + part.name + "'");
      source.segment_motions[p] = std::move(*segment);
    } else if (part.id < 1 || part.id > kNumBodyParts ||
               part.name != PartTable()[part.id - 1].name) {
      return Status::Error(label + " '" + part.name + "' (id " + std::to_string(part.id) +
                           ") is not a body part of the ground truth (core/skeleton/"
                           "body_model.h ids and names) nor a trunk segment (torso_<role>)");
    }
    const auto it = std::find_if(reference_motions.begin(), reference_motions.end(),
                                 [&](const auto& m) { return m.first == part.id; });
    if (it == reference_motions.end()) {
      return Status::Error("model_provenance.reference_part_motions: no entry for part " +
                           std::to_string(part.id) + " (" + part.name + ")");
    }
    source.reference_inverse.push_back(it->second.Inverse());
  }
  return source;
}

StatusOr<std::vector<std::vector<Rigid3d>>> TruePartMotionsOfFrames(
    const ArticulatedModel& model, const GroundTruth& gt, const std::vector<int>& frames,
    const std::vector<std::pair<int, Rigid3d>>& reference_motions) {
  for (int frame : frames) {
    if (frame < 0 || frame >= static_cast<int>(gt.frames.size())) {
      return Status::Error("frame " + std::to_string(frame) +
                           " is not a frame of the ground truth (" +
                           std::to_string(gt.frames.size()) + " frames)");
    }
  }
  SFSAT_ASSIGN_OR_RETURN(const TruePartMotionSource source,
                         ResolveTruePartMotions(model.parts, gt, reference_motions, "model part"));
  std::vector<std::vector<Rigid3d>> motions;
  for (int frame : frames) {
    std::vector<Rigid3d> at_frame;
    for (size_t p = 0; p < model.parts.size(); ++p) {
      at_frame.push_back(source.Motion(gt, model.parts, static_cast<int>(p), frame));
    }
    motions.push_back(std::move(at_frame));
  }
  return motions;
}

StatusOr<std::vector<std::vector<double>>> TrueModelStates(const ArticulatedModel& model,
                                                           const std::string& sequence_dir,
                                                           const std::vector<int>& frames,
                                                           const std::string& reference_sequence) {
  const fs::path gt_dir = fs::path(sequence_dir) / "gt";
  if (!fs::is_directory(gt_dir)) {
    return Status::Error(gt_dir.string() +
                         ": missing: the sequence has no ground truth, so there is no true state "
                         "(sequences written by sfsat render have gt/)");
  }
  SFSAT_ASSIGN_OR_RETURN(const GroundTruth gt, ReadGroundTruthTables(gt_dir.string()));
  nlohmann::json provenance = model.provenance;
  if (!provenance.is_object() || !provenance.contains("reference_part_motions")) {
    std::string reference = reference_sequence;
    if (reference.empty() && provenance.is_object() && provenance.contains("sequence") &&
        provenance["sequence"].is_string()) {
      reference = provenance["sequence"].get<std::string>();
    }
    if (reference.empty()) {
      return Status::Error(
          "the model records neither reference_part_motions nor its reference sequence "
          "(provenance.sequence): its reference pose is unknown relative to the ground truth");
    }
    const int frame = provenance.is_object() && provenance.contains("frame") &&
                              provenance["frame"].is_number_integer()
                          ? provenance["frame"].get<int>()
                          : 0;
    StatusOr<nlohmann::json> motions = ReferencePartMotionsOfFrame(reference, frame, model.parts);
    if (!motions.ok()) return motions.status().WithContext("the model's reference frame");
    provenance["reference_part_motions"] = std::move(*motions);
  }
  SFSAT_ASSIGN_OR_RETURN(const auto reference_motions, ReferencePartMotions(provenance));
  StatusOr<std::vector<std::vector<Rigid3d>>> motions =
      TruePartMotionsOfFrames(model, gt, frames, reference_motions);
  if (!motions.ok()) return motions.status().WithContext(sequence_dir);
  std::vector<std::vector<double>> states;
  for (const std::vector<Rigid3d>& at_frame : *motions) {
    states.push_back(ProjectMotionsOntoState(model, at_frame));
  }
  return states;
}

}  // namespace sfsat
