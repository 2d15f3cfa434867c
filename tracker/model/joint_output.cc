#include "tracker/model/joint_output.h"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "core/geometry/rotation.h"
#include "core/io/json_fields.h"
#include "core/io/option_fields.h"
#include "core/io/output_folder.h"
#include "core/io/ply.h"
#include "core/io/text_file.h"
#include "tracker/model/joint_picture.h"

namespace sfsat {
namespace {

nlohmann::json Vector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json MotionJson(const Rigid3d& m) {
  return {{"aa_rad", Vector(AngleAxisFromQuaternion(m.rotation))}, {"t_m", Vector(m.translation)}};
}

std::string MotionsCsv(const OneJointResult& result) {
  std::ostringstream csv;
  csv.precision(17);
  csv << kJointMotionsCsvHeader << "\n";
  for (const OneJointFrame& f : result.frames) {
    csv << f.frame;
    for (const Rigid3d* m : {&f.base_from_reference, &f.limb_from_reference}) {
      const Eigen::Vector3d aa = AngleAxisFromQuaternion(m->rotation);
      csv << "," << aa.x() << "," << aa.y() << "," << aa.z() << "," << m->translation.x() << ","
          << m->translation.y() << "," << m->translation.z();
    }
    csv << "," << f.base_alignment.final_cost << "," << f.limb_alignment.final_cost << ","
        << f.num_base_csps << "," << f.num_limb_csps << "\n";
  }
  return csv.str();
}

// The sequence frames of the relative motions the joint solve dropped (motion i
// is frame i + 1's).
std::vector<int> DroppedFrames(const OneJointResult& result) {
  std::vector<int> frames;
  for (int i : result.joint.conditioning.dropped) frames.push_back(result.frames[i + 1].frame);
  return frames;
}

}  // namespace

nlohmann::json OneJointJson(const OneJointResult& result, const JointOutputInfo& info) {
  const JointEstimate& j = result.joint;
  const JointConditioning& c = j.conditioning;
  nlohmann::json frames = nlohmann::json::array();
  for (const OneJointFrame& f : result.frames) {
    frames.push_back({{"frame", f.frame},
                      {"base_from_reference", MotionJson(f.base_from_reference)},
                      {"limb_from_reference", MotionJson(f.limb_from_reference)},
                      {"base_csps", f.num_base_csps},
                      {"limb_csps", f.num_limb_csps}});
  }
  return {{"format", kJointFormatName},
          {"version", kJointFormatVersion},
          {"sequence", info.sequence},
          {"joint", info.joint},
          {"kind", JointKindName(j.kind)},
          {"centre_m", Vector(j.centre_m)},
          {"axis", Vector(j.axis)},
          {"residual_rms_mm", j.residual_rms_mm},
          {"conditioning",
           {{"range_deg", c.range_deg},
            {"singular_values", Vector(c.singular_values)},
            {"rank", c.rank},
            {"num_frames", c.num_frames},
            {"dropped_frames", DroppedFrames(result)}}},
          {"num_boundary_points", result.num_boundary_points},
          {"base_explained_fraction", result.base_explained_fraction},
          {"num_points", result.reference_points.size()},
          {"num_moving_points", result.num_moving},
          {"rounds", result.num_rounds},
          {"label_changes", result.label_changes},
          {"prepare_time_s", result.prepare_time_s},
          {"align_time_s", result.align_time_s},
          {"total_time_s", result.total_time_s},
          {"frames", frames}};
}

Status WriteOneJoint(const std::string& dir, const OneJointResult& result,
                     const OneJointOptions& options, const JointOutputInfo& info) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Status::Error(dir + ": cannot create the output directory: " + ec.message());
  // Incomplete from here until the marker is written last.
  std::filesystem::remove(std::filesystem::path(dir) / kOutputMarkerFile, ec);
  SFSAT_RETURN_IF_ERROR(
      WriteTextFile(dir + "/joint.json", JsonText(OneJointJson(result, info)) + "\n"));
  SFSAT_RETURN_IF_ERROR(WriteTextFile(dir + "/motions.csv", MotionsCsv(result)));
  PlyMesh mesh;
  for (size_t i = 0; i < result.reference_points.size(); ++i) {
    mesh.positions.push_back(result.reference_points[i].position_in_world.cast<float>());
    const bool moving = result.moving[i] != 0;
    mesh.colors.push_back(moving ? std::array<uint8_t, 3>{220, 40, 40}
                                 : std::array<uint8_t, 3>{160, 160, 160});
    mesh.labels.push_back(moving ? 1 : 0);
  }
  PlyWriteOptions ply;
  ply.binary = info.binary_ply;
  ply.comments = {
      "sfsat model joint: the reference frame's CSPs (metres, Z up) by part: grey "
      "base (part 0), red moving part (part 1)"};
  SFSAT_RETURN_IF_ERROR(WritePly(dir + "/csps_segmented.ply", mesh, ply));
  const std::string picture_path = dir + "/joint.png";
  if (!cv::imwrite(picture_path, JointPicture(result))) {
    return Status::Error(picture_path + ": cannot write");
  }
  const nlohmann::json config = {
      {"format", kJointFormatName},        {"version", kJointFormatVersion},
      {"sequence", info.sequence},         {"joint", info.joint},
      {"options", OptionsToJson(options)}, {"provenance", info.provenance}};
  SFSAT_RETURN_IF_ERROR(WriteTextFile(dir + "/config.json", JsonText(config) + "\n"));
  return WriteOutputMarker(dir, "joint");
}

}  // namespace sfsat
