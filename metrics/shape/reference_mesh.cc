#include "metrics/shape/reference_mesh.h"

#include <filesystem>

#include "core/ground_truth/ground_truth.h"
#include "core/io/text_file.h"
#include "core/sequence/sequence.h"

namespace sfsat {

const char* ReferenceMeshSourceName(ReferenceMeshSource source) {
  switch (source) {
    case ReferenceMeshSource::kPerFrameMesh:
      return "per_frame_mesh";
    case ReferenceMeshSource::kPosedByPartMotion:
      return "reference_mesh_posed_by_part_motions";
  }
  return "unknown";
}

StatusOr<TriangleMesh> PoseMeshByPartMotions(
    const TriangleMesh& reference, const std::array<Rigid3d, kNumBodyParts>& part_motion) {
  SFSAT_RETURN_IF_ERROR(reference.Check());
  if (!reference.has_part_labels()) {
    return Status::Error("cannot pose the reference mesh by part: it has no part labels");
  }
  TriangleMesh posed = reference;
  for (size_t v = 0; v < posed.positions_m.size(); ++v) {
    const int label = posed.part_labels[v];
    const int part = (label >= 1 && label <= kNumBodyParts) ? label - 1 : 0;
    posed.positions_m[v] = part_motion[part] * reference.positions_m[v];
  }
  return posed;
}

StatusOr<ReferenceMesh> LoadReferenceMeshForFrame(const std::string& sequence_dir, int frame) {
  namespace fs = std::filesystem;
  if (frame < 0)
    return Status::Error("reference mesh: frame must be >= 0, got " + std::to_string(frame));
  const fs::path gt = fs::path(sequence_dir) / "gt";
  std::string name = FrameFileName(frame);  // "000012.png"
  name = name.substr(0, name.find_last_of('.')) + ".ply";
  const fs::path per_frame = gt / "meshes" / name;
  ReferenceMesh result;
  SFSAT_RETURN_IF_ERROR(CheckNotSpecialFile(per_frame.string()));
  if (IsRegularFile(per_frame.string())) {
    result.path = per_frame.string();
    result.source = ReferenceMeshSource::kPerFrameMesh;
    SFSAT_ASSIGN_OR_RETURN(result.mesh, ReadTriangleMeshPly(result.path));
    return result;
  }
  const fs::path reference = gt / "mesh_reference.ply";
  SFSAT_RETURN_IF_ERROR(CheckNotSpecialFile(reference.string()));
  if (!IsRegularFile(reference.string())) {
    return Status::Error("reference mesh: neither " + per_frame.string() + " nor " +
                         reference.string() + " exists");
  }
  SFSAT_ASSIGN_OR_RETURN(const TriangleMesh rest, ReadTriangleMeshPly(reference.string()));
  StatusOr<GroundTruth> truth = ReadGroundTruthTables(gt.string());
  if (!truth.ok()) {
    return truth.status().WithContext("reference mesh: " + per_frame.string() +
                                      " is absent, and posing " + reference.string() +
                                      " needs the ground-truth tables");
  }
  if (frame >= static_cast<int>(truth->frames.size())) {
    return Status::Error("reference mesh: " + (gt / "part_motions.csv").string() + " has " +
                         std::to_string(truth->frames.size()) + " frames, frame " +
                         std::to_string(frame) + " requested");
  }
  StatusOr<TriangleMesh> posed = PoseMeshByPartMotions(rest, truth->frames[frame].part_motion);
  if (!posed.ok()) return posed.status().WithContext(reference.string());
  result.mesh = std::move(posed).value();
  result.path = reference.string();
  result.source = ReferenceMeshSource::kPosedByPartMotion;
  return result;
}

}  // namespace sfsat
