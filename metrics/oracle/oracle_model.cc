#include "metrics/oracle/oracle_model.h"

#include <cmath>
#include <filesystem>
#include <random>

#include "core/ground_truth/ground_truth.h"
#include "core/image/image_io.h"
#include "core/io/ply.h"
#include "core/sequence/sequence.h"
#include "core/skeleton/body_model.h"
#include "core/skeleton/hinge_axis.h"

namespace sfsat {
namespace {

namespace fs = std::filesystem;

struct SampledPoint {
  Eigen::Vector3d position;
  Eigen::Vector3d color;
  int part = 0;
};

// Area-weighted sampling: each triangle gets floor(area / spacing^2) points plus
// one more with probability equal to the remainder, at uniform barycentric positions.
std::vector<SampledPoint> SampleMesh(const PlyMesh& mesh, double spacing_m, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double per_area = 1.0 / (spacing_m * spacing_m);
  std::vector<SampledPoint> samples;
  for (const std::array<int, 3>& tri : mesh.triangles) {
    const Eigen::Vector3d a = mesh.positions[tri[0]].cast<double>();
    const Eigen::Vector3d b = mesh.positions[tri[1]].cast<double>();
    const Eigen::Vector3d c = mesh.positions[tri[2]].cast<double>();
    const double expected = 0.5 * (b - a).cross(c - a).norm() * per_area;
    int count = static_cast<int>(std::floor(expected));
    if (uniform(rng) < expected - count) ++count;
    for (int s = 0; s < count; ++s) {
      double u = uniform(rng), v = uniform(rng);
      if (u + v > 1.0) {
        u = 1.0 - u;
        v = 1.0 - v;
      }
      const double w[3] = {1.0 - u - v, u, v};
      SampledPoint p;
      p.position = w[0] * a + w[1] * b + w[2] * c;
      p.color = Eigen::Vector3d::Zero();
      for (int k = 0; k < 3; ++k) {
        for (int ch = 0; ch < 3; ++ch) p.color[ch] += w[k] * mesh.colors[tri[k]][ch] / 255.0;
      }
      const int nearest = w[0] >= w[1] && w[0] >= w[2] ? 0 : (w[1] >= w[2] ? 1 : 2);
      p.part = mesh.labels[tri[nearest]];
      samples.push_back(p);
    }
  }
  return samples;
}

// Replaces each point's albedo by the mean color of the reference images where the
// point is visible: visible when the true depth map (gt/depth) at its pixel is
// within kDepthToleranceM of the point's own depth. Points seen by no view keep
// their albedo.
constexpr double kDepthToleranceM = 0.015;

Status ColorPointsFromReferenceViews(const std::string& gt_dir, int frame,
                                     ArticulatedModel* model) {
  std::vector<Eigen::Vector3d> sum(model->points.size(), Eigen::Vector3d::Zero());
  std::vector<int> count(model->points.size(), 0);
  for (int k = 0; k < model->reference_cameras.size(); ++k) {
    const Camera& camera = model->reference_cameras.cameras[k];
    char name[32];
    std::snprintf(name, sizeof(name), "%06d.png", frame);
    const std::string path = (fs::path(gt_dir) / "depth" / camera.name / name).string();
    SFSAT_ASSIGN_OR_RETURN(const cv::Mat depth_mm,
                           ReadDepthPng(path, model->reference_images[k].size()));
    const cv::Mat& image = model->reference_images[k];
    for (size_t i = 0; i < model->points.size(); ++i) {
      const Eigen::Vector3d p = model->points[i].position_in_reference_m;
      const Eigen::Vector3d in_cam = camera.cam_from_world * p;
      const std::optional<Eigen::Vector2d> uv = camera.Project(p);
      if (!uv) continue;
      const int u = static_cast<int>(std::lround((*uv)[0]));
      const int v = static_cast<int>(std::lround((*uv)[1]));
      if (u < 0 || v < 0 || u >= image.cols || v >= image.rows) continue;
      const uint16_t d = depth_mm.at<uint16_t>(v, u);
      if (d == 0 || std::abs(d * 1e-3 - in_cam.z()) > kDepthToleranceM) continue;
      const cv::Vec3b bgr = image.at<cv::Vec3b>(v, u);
      sum[i] += Eigen::Vector3d(bgr[2], bgr[1], bgr[0]) / 255.0;
      ++count[i];
    }
  }
  for (size_t i = 0; i < model->points.size(); ++i) {
    if (count[i] > 0) model->points[i].color_rgb = sum[i] / count[i];
  }
  return Status::Ok();
}

// gt/mesh_reference.ply with the colors and body part labels the sampling
// needs.
StatusOr<PlyMesh> ReadReferenceMesh(const std::string& gt_dir) {
  const std::string mesh_path = (fs::path(gt_dir) / "mesh_reference.ply").string();
  SFSAT_ASSIGN_OR_RETURN(PlyMesh mesh, ReadPly(mesh_path));
  if (mesh.triangles.empty()) return Status::Error(mesh_path + ": expected a triangle mesh");
  if (mesh.colors.size() != mesh.positions.size()) {
    return Status::Error(mesh_path + ": expected vertex colors (red, green, blue)");
  }
  if (mesh.labels.size() != mesh.positions.size()) {
    return Status::Error(mesh_path + ": expected a vertex property 'part'");
  }
  for (size_t i = 0; i < mesh.labels.size(); ++i) {
    if (mesh.labels[i] < 1 || mesh.labels[i] > kNumBodyParts) {
      return Status::Error(mesh_path + ": vertex " + std::to_string(i) + ": property 'part': " +
                           std::to_string(mesh.labels[i]) + " is not a body part id (1-9)");
    }
  }
  return mesh;
}

// Trunk segments (options.trunk_joints, bottom up): their motions to the frame
// and the rest heights of their joints, and the map from the reference pose to
// the rest pose that those heights are measured in.
struct TrunkSegments {
  std::vector<Rigid3d> motion;
  std::vector<double> height_m;
  Rigid3d rest_from_reference;
};

StatusOr<TrunkSegments> ResolveTrunkSegments(const GroundTruth& gt, const std::string& gt_dir,
                                             int frame, const std::vector<std::string>& roles) {
  TrunkSegments segments;
  if (roles.empty()) return segments;
  const Skeleton& skeleton = gt.skeleton;
  const std::vector<Rigid3d> rest = skeleton.WorldFromJointRest();
  const std::string skeleton_path = (fs::path(gt_dir) / "skeleton.json").string();
  const int pelvis = skeleton.FindRole("pelvis");
  if (pelvis < 0) return Status::Error(skeleton_path + ": no joint with role 'pelvis'");
  const std::vector<BodyPart> joint_parts = JointParts(skeleton);
  for (const std::string& role : roles) {
    const int j = skeleton.FindRole(role);
    if (j < 0) {
      return Status::Error(skeleton_path + ": trunk_joints: '" + role +
                           "': no joint of the skeleton has this role (the avatar's role map "
                           "does not map it)");
    }
    if (joint_parts[j] != BodyPart::kTorso || j == pelvis) {
      return Status::Error(skeleton_path + ": trunk_joints: '" + role +
                           "' is not a torso joint above the pelvis of the skeleton");
    }
    const double height = rest[j].translation.z();
    if (!segments.height_m.empty() && !(height > segments.height_m.back())) {
      return Status::Error(skeleton_path + ": trunk_joints: '" + role +
                           "' is not above the joint before it at the rest pose");
    }
    segments.height_m.push_back(height);
    SFSAT_ASSIGN_OR_RETURN(const std::vector<Rigid3d> motions, JointRoleMotions(gt, role));
    segments.motion.push_back(motions[frame]);
  }
  const std::vector<Rigid3d> reference = skeleton.WorldFromJoint(gt.reference_pose);
  segments.rest_from_reference = rest[pelvis] * reference[pelvis].Inverse();
  return segments;
}

// The model's points: mesh samples moved to the frame by their part's motion;
// torso samples above a trunk joint's rest height go to that segment.
void AddSampledPoints(const PlyMesh& mesh, const GroundTruthFrame& truth,
                      const TrunkSegments& segments, const OracleModelOptions& options,
                      ArticulatedModel* model) {
  for (const SampledPoint& s : SampleMesh(mesh, options.spacing_m, options.seed)) {
    ModelPoint point;
    point.part_id = s.part;
    point.position_in_reference_m = truth.part_motion[s.part - 1] * s.position;
    if (s.part == static_cast<int>(BodyPart::kTorso) && !segments.height_m.empty()) {
      const double height = (segments.rest_from_reference * s.position).z();
      for (size_t k = segments.height_m.size(); k-- > 0;) {
        if (height < segments.height_m[k]) continue;
        point.part_id = kFirstTrunkSegmentPartId + static_cast<int>(k);
        point.position_in_reference_m = segments.motion[k] * s.position;
        break;
      }
    }
    point.color_rgb = s.color.cwiseMax(0.0).cwiseMin(1.0);
    model->points.push_back(point);
  }
}

// Joint positions, hinge axes, end sites and the torso pivot at the frame.
Status PlaceJointsAndEndSites(const Skeleton& skeleton, const GroundTruthFrame& truth,
                              const std::string& gt_dir, const TrunkSegments& segments,
                              ArticulatedModel* model) {
  for (ModelJoint& joint : model->joints) {
    const int j = skeleton.FindRole(joint.role);
    if (j < 0) {
      return Status::Error((fs::path(gt_dir) / "skeleton.json").string() +
                           ": no joint with role '" + joint.role + "'");
    }
    joint.position_in_reference_m = truth.world_from_joint[j].translation;
    if (joint.type == JointType::kHinge) {
      joint.hinge_axis_in_reference = TrueHingeAxis(skeleton, truth, j);
    }
  }
  // End sites: the tracked model has no DOF for them, but their error shows what the
  // hinge angles do to the limb ends.
  const std::pair<const char*, int> kEndSites[] = {{"pelvis", 1},     {"head", 1},
                                                   {"left_wrist", 3}, {"right_wrist", 5},
                                                   {"left_ankle", 7}, {"right_ankle", 9}};
  for (const auto& [role, part_id] : kEndSites) {
    const int j = skeleton.FindRole(role);
    if (j < 0) continue;
    ModelEndSite site;
    site.role = role;
    site.part_id = part_id;
    // The head rides on the highest trunk segment.
    if (site.role == "head" && !segments.motion.empty()) {
      site.part_id = kFirstTrunkSegmentPartId + static_cast<int>(segments.motion.size()) - 1;
    }
    site.position_in_reference_m = truth.world_from_joint[j].translation;
    model->end_sites.push_back(site);
  }
  const int pelvis = skeleton.FindRole("pelvis");
  model->torso_pivot_in_reference_m = truth.world_from_joint[pelvis >= 0 ? pelvis : 0].translation;
  return Status::Ok();
}

// The true part motions (from the avatar's rest pose) at the reference frame: what
// metrics needs to put the tracker's angles (relative to this frame) next to the
// ground truth's (relative to the rest pose). The tracker never reads provenance.
nlohmann::json ReferencePartMotionsJson(const GroundTruthFrame& truth,
                                        const TrunkSegments& segments) {
  nlohmann::json reference_part_motions = nlohmann::json::array();
  const auto add_reference_motion = [&](int part, const Rigid3d& m) {
    reference_part_motions.push_back(
        {{"part", part},
         {"q_wxyz", {m.rotation.w(), m.rotation.x(), m.rotation.y(), m.rotation.z()}},
         {"t_m", {m.translation.x(), m.translation.y(), m.translation.z()}}});
  };
  for (int part = 1; part <= kNumBodyParts; ++part) {
    add_reference_motion(part, truth.part_motion[part - 1]);
  }
  for (size_t k = 0; k < segments.motion.size(); ++k) {
    add_reference_motion(kFirstTrunkSegmentPartId + static_cast<int>(k), segments.motion[k]);
  }
  return reference_part_motions;
}

}  // namespace

Eigen::Vector3d TrueHingeAxis(const Skeleton& skeleton, const GroundTruthFrame& truth, int j) {
  const int parent = skeleton.joint(j).parent;
  if (parent < 0) return Eigen::Vector3d::UnitX();
  const Rigid3d rest = skeleton.WorldFromJointRest()[parent];
  const Eigen::Quaterniond motion =
      truth.world_from_joint[parent].rotation * rest.rotation.conjugate();
  return (motion * RestHingeAxis(skeleton, j)).normalized();
}

Status OracleModelOptions::Check() const {
  if (!(spacing_m >= 0.001 && spacing_m <= 0.1)) {
    return Status::Error("spacing_m: expected a spacing in [0.001, 0.1] metres, got " +
                         std::to_string(spacing_m));
  }
  return Status::Ok();
}

StatusOr<ArticulatedModel> BuildOracleModel(const std::string& sequence_dir, int frame,
                                            double spacing_m) {
  OracleModelOptions options;
  options.spacing_m = spacing_m;
  return BuildOracleModel(sequence_dir, frame, options);
}

StatusOr<ArticulatedModel> BuildOracleModel(const std::string& sequence_dir, int frame,
                                            const OracleModelOptions& options) {
  SFSAT_RETURN_IF_ERROR(options.Check().WithContext("BuildOracleModel"));
  SFSAT_ASSIGN_OR_RETURN(const SequenceReader reader, SequenceReader::Open(sequence_dir));
  if (frame < 0 || frame >= reader.info().num_frames) {
    return Status::Error(sequence_dir + ": frame " + std::to_string(frame) + " out of range [0, " +
                         std::to_string(reader.info().num_frames) + ")");
  }
  const std::string gt_dir = (fs::path(sequence_dir) / "gt").string();
  SFSAT_ASSIGN_OR_RETURN(const GroundTruth gt, ReadGroundTruthTables(gt_dir));
  if (frame >= static_cast<int>(gt.frames.size())) {
    return Status::Error(gt_dir + ": ground truth has " + std::to_string(gt.frames.size()) +
                         " frames, frame " + std::to_string(frame) + " requested");
  }
  const GroundTruthFrame& truth = gt.frames[frame];
  SFSAT_ASSIGN_OR_RETURN(const PlyMesh mesh, ReadReferenceMesh(gt_dir));
  const Skeleton& skeleton = gt.skeleton;
  if (static_cast<int>(truth.world_from_joint.size()) != skeleton.num_joints()) {
    return Status::Error(gt_dir + ": poses of frame " + std::to_string(frame) +
                         " do not cover the skeleton's joints");
  }
  ArticulatedModel model = TrunkSegmentBodyModelStructure(options.trunk_joints);
  SFSAT_ASSIGN_OR_RETURN(const TrunkSegments segments,
                         ResolveTrunkSegments(gt, gt_dir, frame, options.trunk_joints));
  AddSampledPoints(mesh, truth, segments, options, &model);
  SFSAT_RETURN_IF_ERROR(PlaceJointsAndEndSites(skeleton, truth, gt_dir, segments, &model));

  model.reference_cameras = reader.calibration();
  for (int k = 0; k < reader.calibration().size(); ++k) {
    SFSAT_ASSIGN_OR_RETURN(cv::Mat image, reader.ReadImage(k, frame));
    SFSAT_ASSIGN_OR_RETURN(cv::Mat mask, reader.ReadMask(k, frame));
    model.reference_images.push_back(image);
    model.reference_masks.push_back(mask);
  }
  if (options.colors_from_images) {
    SFSAT_RETURN_IF_ERROR(ColorPointsFromReferenceViews(gt_dir, frame, &model));
  }
  model.provenance = {{"builder", "oracle"},
                      {"sequence", sequence_dir},
                      {"frame", frame},
                      {"spacing_m", options.spacing_m},
                      {"seed", options.seed},
                      {"colors_from_images", options.colors_from_images},
                      {"trunk_joints", options.trunk_joints},
                      {"source", "gt/mesh_reference.ply, gt/skeleton.json, gt/poses.csv"},
                      {"reference_part_motions", ReferencePartMotionsJson(truth, segments)}};
  SFSAT_RETURN_IF_ERROR(model.Validate().WithContext("BuildOracleModel"));
  return model;
}
}  // namespace sfsat
