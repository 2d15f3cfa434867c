#include "core/ground_truth/ground_truth.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/geometry/rotation.h"
#include "core/io/csv_table.h"
#include "core/io/json_fields.h"
#include "core/io/output_folder.h"
#include "core/io/text_file.h"

namespace sfsat {
namespace fs = std::filesystem;

namespace {

constexpr const char* kSkeletonFormat = "sfsat-gt-skeleton";
constexpr int kSkeletonVersion = 1;
constexpr const char* kPosesHeader =
    "frame,joint,role,part,pos_x_m,pos_y_m,pos_z_m,world_qw,world_qx,world_qy,world_qz,local_qw,"
    "local_qx,local_qy,local_qz";
constexpr const char* kPartMotionsHeader = "frame,part,qw,qx,qy,qz,tx_m,ty_m,tz_m";
constexpr const char* kJointAnglesHeader =
    "frame,role,qw,qx,qy,qz,aa_x_deg,aa_y_deg,aa_z_deg,angle_deg";

// World transform of the joint that carries each part (index part id - 1), or -1.
std::array<int, kNumBodyParts> PartRootJoints(const Skeleton& skeleton) {
  std::array<int, kNumBodyParts> roots;
  for (int p = 0; p < kNumBodyParts; ++p) {
    const PartInfo& info = PartTable()[p];
    if (info.part == BodyPart::kTorso) {
      const int pelvis = skeleton.FindRole("pelvis");
      roots[p] = pelvis >= 0 ? pelvis : (skeleton.num_joints() > 0 ? 0 : -1);
    } else {
      roots[p] = skeleton.FindRole(info.root_role);
    }
  }
  return roots;
}

}  // namespace

GroundTruthFrame ComputeGroundTruthFrame(const Skeleton& skeleton,
                                         const std::vector<Rigid3d>& world_from_joint,
                                         const std::vector<Rigid3d>& world_from_joint_reference) {
  GroundTruthFrame frame;
  frame.world_from_joint = world_from_joint;
  const std::array<int, kNumBodyParts> roots = PartRootJoints(skeleton);
  for (int p = 0; p < kNumBodyParts; ++p) {
    int joint = roots[p];
    // A part the skeleton lacks moves with the torso (its motion is then the torso's).
    if (joint < 0) joint = roots[0];
    if (joint < 0 || joint >= static_cast<int>(world_from_joint.size()) ||
        joint >= static_cast<int>(world_from_joint_reference.size())) {
      frame.part_motion[p] = Rigid3d::Identity();
      continue;
    }
    frame.part_motion[p] = world_from_joint[joint] * world_from_joint_reference[joint].Inverse();
  }
  const auto& joints = TrackerJointTable();
  for (int j = 0; j < static_cast<int>(joints.size()); ++j) {
    const BodyPart child = joints[j].child;
    const BodyPart parent = GetPartInfo(child).parent;
    const Eigen::Quaterniond& r_parent = frame.part_motion[static_cast<int>(parent) - 1].rotation;
    const Eigen::Quaterniond& r_child = frame.part_motion[static_cast<int>(child) - 1].rotation;
    frame.joint_angle[j] = (r_parent.conjugate() * r_child).normalized();
  }
  return frame;
}

StatusOr<std::vector<Rigid3d>> JointRoleMotions(const GroundTruth& gt, const std::string& role) {
  const int joint = gt.skeleton.FindRole(role);
  if (joint < 0) {
    return Status::Error("ground truth skeleton: no joint with role '" + role + "'");
  }
  const std::vector<Rigid3d> reference = gt.skeleton.WorldFromJoint(gt.reference_pose);
  const Rigid3d reference_inverse = reference[joint].Inverse();
  std::vector<Rigid3d> motions;
  motions.reserve(gt.frames.size());
  for (const GroundTruthFrame& frame : gt.frames) {
    motions.push_back(frame.world_from_joint[joint] * reference_inverse);
  }
  return motions;
}

namespace {

nlohmann::json QuatJson(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }
nlohmann::json VecJson(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

Status WriteGroundTruthTables(const std::string& gt_dir, const GroundTruth& gt) {
  const Skeleton& skeleton = gt.skeleton;
  SFSAT_RETURN_IF_ERROR(skeleton.Validate().WithContext("ground truth"));
  const int num_joints = skeleton.num_joints();
  if (static_cast<int>(gt.reference_pose.local_rotations.size()) != num_joints) {
    return Status::Error("ground truth: reference pose has " +
                         std::to_string(gt.reference_pose.local_rotations.size()) +
                         " rotations for " + std::to_string(num_joints) + " joints");
  }
  for (const Joint& joint : skeleton.joints()) {
    if (!IsCsvSafe(joint.name)) {
      return Status::Error("ground truth: joint name '" + joint.name +
                           "' contains a comma, quote or newline");
    }
  }
  for (size_t f = 0; f < gt.frames.size(); ++f) {
    if (static_cast<int>(gt.frames[f].world_from_joint.size()) != num_joints) {
      return Status::Error("ground truth: frame " + std::to_string(f) + " has " +
                           std::to_string(gt.frames[f].world_from_joint.size()) +
                           " joint transforms for " + std::to_string(num_joints) + " joints");
    }
  }
  std::error_code ec;
  fs::create_directories(gt_dir, ec);
  if (ec) return Status::Error(gt_dir + ": cannot create directory: " + ec.message());

  const std::vector<BodyPart> parts = JointParts(skeleton);
  const std::array<int, kNumBodyParts> roots = PartRootJoints(skeleton);
  nlohmann::json j;
  j["format"] = kSkeletonFormat;
  j["version"] = kSkeletonVersion;
  j["joints"] = nlohmann::json::array();
  for (int i = 0; i < num_joints; ++i) {
    const Joint& joint = skeleton.joint(i);
    j["joints"].push_back({{"name", joint.name},
                           {"parent", joint.parent},
                           {"role", joint.role},
                           {"part", std::string(PartName(parts[i]))},
                           {"parent_from_joint_rest",
                            {{"q_wxyz", QuatJson(joint.parent_from_joint_rest.rotation)},
                             {"t_m", VecJson(joint.parent_from_joint_rest.translation)}}}});
  }
  nlohmann::json rotations = nlohmann::json::array();
  for (const Eigen::Quaterniond& q : gt.reference_pose.local_rotations)
    rotations.push_back(QuatJson(q));
  j["reference_pose"] = {{"root_translation_m", VecJson(gt.reference_pose.root_translation)},
                         {"local_rotations_wxyz", rotations}};
  j["parts"] = nlohmann::json::array();
  for (int p = 0; p < kNumBodyParts; ++p) {
    const PartInfo& info = PartTable()[p];
    j["parts"].push_back({{"id", static_cast<int>(info.part)},
                          {"name", info.name},
                          {"root_role", info.root_role},
                          {"end_role", info.end_role},
                          {"parent", std::string(PartName(info.parent))},
                          {"root_joint", roots[p] >= 0 ? skeleton.joint(roots[p]).name : ""}});
  }
  j["num_frames"] = gt.frames.size();
  SFSAT_RETURN_IF_ERROR(
      WriteTextFile((fs::path(gt_dir) / "skeleton.json").string(), JsonText(j) + "\n"));

  std::ostringstream poses, motions, angles;
  poses << kPosesHeader << "\n";
  motions << kPartMotionsHeader << "\n";
  angles << kJointAnglesHeader << "\n";
  // Local rotations are recovered from the world transforms (they are what FK inverts).
  for (size_t f = 0; f < gt.frames.size(); ++f) {
    const GroundTruthFrame& frame = gt.frames[f];
    for (int i = 0; i < num_joints; ++i) {
      const Joint& joint = skeleton.joint(i);
      const Rigid3d& w = frame.world_from_joint[i];
      const Eigen::Quaterniond parent_rotation = joint.parent >= 0
                                                     ? frame.world_from_joint[joint.parent].rotation
                                                     : Eigen::Quaterniond::Identity();
      Eigen::Quaterniond local = (joint.parent_from_joint_rest.rotation.conjugate() *
                                  parent_rotation.conjugate() * w.rotation)
                                     .normalized();
      if (local.w() < 0) local.coeffs() = -local.coeffs();
      poses << f << ',' << joint.name << ',' << joint.role << ',' << PartName(parts[i]) << ','
            << FormatShortest(w.translation.x()) << ',' << FormatShortest(w.translation.y()) << ','
            << FormatShortest(w.translation.z()) << ',' << FormatShortest(w.rotation.w()) << ','
            << FormatShortest(w.rotation.x()) << ',' << FormatShortest(w.rotation.y()) << ','
            << FormatShortest(w.rotation.z()) << ',' << FormatShortest(local.w()) << ','
            << FormatShortest(local.x()) << ',' << FormatShortest(local.y()) << ','
            << FormatShortest(local.z()) << "\n";
    }
    for (int p = 0; p < kNumBodyParts; ++p) {
      const Rigid3d& m = frame.part_motion[p];
      motions << f << ',' << PartTable()[p].name << ',' << FormatShortest(m.rotation.w()) << ','
              << FormatShortest(m.rotation.x()) << ',' << FormatShortest(m.rotation.y()) << ','
              << FormatShortest(m.rotation.z()) << ',' << FormatShortest(m.translation.x()) << ','
              << FormatShortest(m.translation.y()) << ',' << FormatShortest(m.translation.z())
              << "\n";
    }
    for (int k = 0; k < 8; ++k) {
      const Eigen::Quaterniond& q = frame.joint_angle[k];
      const Eigen::Vector3d aa = AngleAxisFromQuaternion(q);
      angles << f << ',' << TrackerJointTable()[k].role << ',' << FormatShortest(q.w()) << ','
             << FormatShortest(q.x()) << ',' << FormatShortest(q.y()) << ','
             << FormatShortest(q.z()) << ',' << FormatShortest(RadToDeg(aa.x())) << ','
             << FormatShortest(RadToDeg(aa.y())) << ',' << FormatShortest(RadToDeg(aa.z())) << ','
             << FormatShortest(RadToDeg(aa.norm())) << "\n";
    }
  }
  SFSAT_RETURN_IF_ERROR(WriteTextFile((fs::path(gt_dir) / "poses.csv").string(), poses.str()));
  SFSAT_RETURN_IF_ERROR(
      WriteTextFile((fs::path(gt_dir) / "part_motions.csv").string(), motions.str()));
  SFSAT_RETURN_IF_ERROR(
      WriteTextFile((fs::path(gt_dir) / "joint_angles.csv").string(), angles.str()));
  return Status::Ok();
}

namespace {

StatusOr<Eigen::Quaterniond> JsonQuat(const std::string& where, const nlohmann::json& v) {
  if (!v.is_array() || v.size() != 4) return Status::Error(where + ": expected [w, x, y, z]");
  for (const auto& x : v) {
    if (!x.is_number()) return Status::Error(where + ": expected [w, x, y, z] numbers");
  }
  const Eigen::Quaterniond q(v[0].get<double>(), v[1].get<double>(), v[2].get<double>(),
                             v[3].get<double>());
  if (!q.coeffs().allFinite() || std::abs(q.norm() - 1.0) > 1e-6) {
    return Status::Error(where + ": expected a unit quaternion [w, x, y, z]");
  }
  return q.normalized();
}

StatusOr<Eigen::Vector3d> JsonVec(const std::string& where, const nlohmann::json& v) {
  if (!v.is_array() || v.size() != 3) return Status::Error(where + ": expected [x, y, z]");
  Eigen::Vector3d out;
  for (int k = 0; k < 3; ++k) {
    if (!v[k].is_number()) return Status::Error(where + ": expected [x, y, z] numbers");
    out[k] = v[k].get<double>();
  }
  if (!out.allFinite()) return Status::Error(where + ": expected finite numbers");
  return out;
}

StatusOr<GroundTruth> ReadSkeletonJson(const std::string& path) {
  SFSAT_RETURN_IF_ERROR(CheckNotSpecialFile(path));
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(path + ": cannot open (missing or unreadable file)");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  SFSAT_ASSIGN_OR_RETURN(nlohmann::json j, ParseJsonText(text, path));
  if (!j.is_object()) return Status::Error(path + ": expected a JSON object");
  const JsonFieldReader fields(path);
  SFSAT_RETURN_IF_ERROR(fields.KnownKeys(
      j, "", {"format", "version", "joints", "reference_pose", "parts", "num_frames"}));
  if (!j.contains("format") || j["format"] != kSkeletonFormat) {
    return Status::Error(path + ": field 'format': expected \"" + std::string(kSkeletonFormat) +
                         "\"");
  }
  if (!j.contains("version") || j["version"] != kSkeletonVersion) {
    return Status::Error(path + ": field 'version': expected " + std::to_string(kSkeletonVersion));
  }
  if (!j.contains("joints") || !j["joints"].is_array() || j["joints"].empty()) {
    return Status::Error(path + ": field 'joints': expected a non-empty list");
  }
  std::vector<Joint> joints;
  std::vector<std::string> part_names;
  for (size_t i = 0; i < j["joints"].size(); ++i) {
    const nlohmann::json& item = j["joints"][i];
    SFSAT_RETURN_IF_ERROR(
        fields.KnownKeys(item, IndexedField("joints", i, ""),
                         {"name", "parent", "role", "part", "parent_from_joint_rest"}));
    const std::string where = path + ": field 'joints[" + std::to_string(i) + "]";
    if (!item.is_object()) return Status::Error(where + "': expected an object");
    Joint joint;
    if (!item.contains("name") || !item["name"].is_string()) {
      return Status::Error(where + ".name': expected a string");
    }
    joint.name = item["name"].get<std::string>();
    if (!item.contains("parent") || !item["parent"].is_number_integer()) {
      return Status::Error(where + ".parent': expected an integer");
    }
    joint.parent = item["parent"].get<int>();
    if (!item.contains("role") || !item["role"].is_string()) {
      return Status::Error(where + ".role': expected a string");
    }
    joint.role = item["role"].get<std::string>();
    if (!item.contains("part") || !item["part"].is_string()) {
      return Status::Error(where + ".part': expected a part name");
    }
    part_names.push_back(item["part"].get<std::string>());
    if (!item.contains("parent_from_joint_rest") || !item["parent_from_joint_rest"].is_object()) {
      return Status::Error(where + ".parent_from_joint_rest': expected an object");
    }
    const nlohmann::json& rest = item["parent_from_joint_rest"];
    SFSAT_ASSIGN_OR_RETURN(joint.parent_from_joint_rest.rotation,
                           JsonQuat(where + ".parent_from_joint_rest.q_wxyz'",
                                    rest.value("q_wxyz", nlohmann::json())));
    SFSAT_ASSIGN_OR_RETURN(
        joint.parent_from_joint_rest.translation,
        JsonVec(where + ".parent_from_joint_rest.t_m'", rest.value("t_m", nlohmann::json())));
    joints.push_back(joint);
  }
  GroundTruth gt;
  gt.skeleton = Skeleton(std::move(joints));
  SFSAT_RETURN_IF_ERROR(gt.skeleton.Validate().WithContext(path + ": field 'joints'"));
  const std::vector<BodyPart> parts = JointParts(gt.skeleton);
  for (int i = 0; i < gt.skeleton.num_joints(); ++i) {
    if (part_names[i] != PartName(parts[i])) {
      return Status::Error(path + ": field 'joints[" + std::to_string(i) + "].part': expected '" +
                           std::string(PartName(parts[i])) + "' (from the roles), got '" +
                           part_names[i] + "'");
    }
  }
  if (!j.contains("reference_pose") || !j["reference_pose"].is_object()) {
    return Status::Error(path + ": field 'reference_pose': expected an object");
  }
  const nlohmann::json& ref = j["reference_pose"];
  SFSAT_ASSIGN_OR_RETURN(gt.reference_pose.root_translation,
                         JsonVec(path + ": field 'reference_pose.root_translation_m'",
                                 ref.value("root_translation_m", nlohmann::json())));
  const nlohmann::json rotations = ref.value("local_rotations_wxyz", nlohmann::json());
  if (!rotations.is_array() || static_cast<int>(rotations.size()) != gt.skeleton.num_joints()) {
    return Status::Error(path + ": field 'reference_pose.local_rotations_wxyz': expected " +
                         std::to_string(gt.skeleton.num_joints()) + " quaternions");
  }
  for (size_t i = 0; i < rotations.size(); ++i) {
    SFSAT_ASSIGN_OR_RETURN(
        const Eigen::Quaterniond q,
        JsonQuat(path + ": field 'reference_pose.local_rotations_wxyz[" + std::to_string(i) + "]'",
                 rotations[i]));
    gt.reference_pose.local_rotations.push_back(q);
  }
  return gt;
}

}  // namespace

StatusOr<GroundTruth> ReadGroundTruthTables(const std::string& gt_dir) {
  const fs::path dir(gt_dir);
  // gt/ lies inside a sequence folder; one an interrupted render left elsewhere
  // is reported as such rather than as a missing file.
  SFSAT_RETURN_IF_ERROR(CheckNotInterrupted(dir.parent_path().string(), "sequence"));
  SFSAT_ASSIGN_OR_RETURN(GroundTruth gt, ReadSkeletonJson((dir / "skeleton.json").string()));
  const Skeleton& skeleton = gt.skeleton;
  const int num_joints = skeleton.num_joints();
  const std::vector<BodyPart> parts = JointParts(skeleton);

  SFSAT_ASSIGN_OR_RETURN(const CsvTable poses,
                         CsvTable::Open((dir / "poses.csv").string(), kPosesHeader));
  if (poses.num_rows() % num_joints != 0) {
    return Status::Error(poses.path() + ": " + std::to_string(poses.num_rows()) +
                         " rows is not a whole number of frames of " + std::to_string(num_joints) +
                         " joints");
  }
  const int num_frames = poses.num_rows() / num_joints;
  gt.frames.resize(num_frames);
  for (int r = 0; r < poses.num_rows(); ++r) {
    const int f = r / num_joints, i = r % num_joints;
    SFSAT_ASSIGN_OR_RETURN(const std::vector<std::string> row, poses.Row(r));
    SFSAT_RETURN_IF_ERROR(poses.Expect(r, row, 0, std::to_string(f)));
    SFSAT_RETURN_IF_ERROR(poses.Expect(r, row, 1, skeleton.joint(i).name));
    SFSAT_RETURN_IF_ERROR(poses.Expect(r, row, 2, skeleton.joint(i).role));
    SFSAT_RETURN_IF_ERROR(poses.Expect(r, row, 3, std::string(PartName(parts[i]))));
    Rigid3d w;
    SFSAT_ASSIGN_OR_RETURN(w.translation, poses.Vector(r, row, 4));
    SFSAT_ASSIGN_OR_RETURN(w.rotation, poses.Quaternion(r, row, 7));
    w.rotation.normalize();
    SFSAT_ASSIGN_OR_RETURN(const Eigen::Quaterniond local, poses.Quaternion(r, row, 11));
    (void)local;  // redundant with the world rotations; validated only
    gt.frames[f].world_from_joint.push_back(w);
  }

  SFSAT_ASSIGN_OR_RETURN(const CsvTable motions,
                         CsvTable::Open((dir / "part_motions.csv").string(), kPartMotionsHeader));
  if (motions.num_rows() != num_frames * kNumBodyParts) {
    return Status::Error(motions.path() + ": expected " +
                         std::to_string(num_frames * kNumBodyParts) + " rows (" +
                         std::to_string(num_frames) + " frames x " + std::to_string(kNumBodyParts) +
                         " parts), got " + std::to_string(motions.num_rows()));
  }
  for (int r = 0; r < motions.num_rows(); ++r) {
    const int f = r / kNumBodyParts, p = r % kNumBodyParts;
    SFSAT_ASSIGN_OR_RETURN(const std::vector<std::string> row, motions.Row(r));
    SFSAT_RETURN_IF_ERROR(motions.Expect(r, row, 0, std::to_string(f)));
    SFSAT_RETURN_IF_ERROR(motions.Expect(r, row, 1, PartTable()[p].name));
    Rigid3d m;
    SFSAT_ASSIGN_OR_RETURN(m.rotation, motions.Quaternion(r, row, 2));
    m.rotation.normalize();
    SFSAT_ASSIGN_OR_RETURN(m.translation, motions.Vector(r, row, 6));
    gt.frames[f].part_motion[p] = m;
  }

  SFSAT_ASSIGN_OR_RETURN(const CsvTable angles,
                         CsvTable::Open((dir / "joint_angles.csv").string(), kJointAnglesHeader));
  constexpr int kNumTrackerJoints = 8;
  if (angles.num_rows() != num_frames * kNumTrackerJoints) {
    return Status::Error(angles.path() + ": expected " +
                         std::to_string(num_frames * kNumTrackerJoints) + " rows (" +
                         std::to_string(num_frames) + " frames x 8 joints), got " +
                         std::to_string(angles.num_rows()));
  }
  for (int r = 0; r < angles.num_rows(); ++r) {
    const int f = r / kNumTrackerJoints, k = r % kNumTrackerJoints;
    SFSAT_ASSIGN_OR_RETURN(const std::vector<std::string> row, angles.Row(r));
    SFSAT_RETURN_IF_ERROR(angles.Expect(r, row, 0, std::to_string(f)));
    SFSAT_RETURN_IF_ERROR(angles.Expect(r, row, 1, TrackerJointTable()[k].role));
    SFSAT_ASSIGN_OR_RETURN(const Eigen::Quaterniond q, angles.Quaternion(r, row, 2));
    SFSAT_ASSIGN_OR_RETURN(const Eigen::Vector3d aa_deg, angles.Vector(r, row, 6));
    SFSAT_ASSIGN_OR_RETURN(const double angle_deg, angles.Number(r, row, 9));
    // The degree columns are for people; they must agree with the quaternion.
    const Eigen::Vector3d aa = AngleAxisFromQuaternion(q);
    if ((RadToDeg(aa.norm()) - angle_deg) > 1e-3 || (RadToDeg(aa.norm()) - angle_deg) < -1e-3) {
      return Status::Error(angles.Where(r, 9) + ": " + row[9] +
                           " disagrees with the quaternion's angle " +
                           std::to_string(RadToDeg(aa.norm())) + " deg");
    }
    if (aa_deg.norm() < 179.0 && (aa_deg - aa * (180.0 / kPi)).norm() > 1e-3) {
      return Status::Error(angles.Where(r, 6) +
                           ": the angle-axis columns disagree with the quaternion");
    }
    gt.frames[f].joint_angle[k] = q.normalized();
  }
  return gt;
}

}  // namespace sfsat
