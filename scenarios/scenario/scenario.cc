#include "scenarios/scenario/scenario.h"

#include <cstdlib>
#include <filesystem>
#include <set>

#include "core/io/bvh.h"
#include "core/io/text_file.h"
#include "scenarios/bvh/retarget.h"
#include "scenarios/util/yaml_fields.h"

#ifndef SFSAT_SOURCE_DIR
#error "SFSAT_SOURCE_DIR must be defined by the build (top-level CMakeLists.txt)"
#endif

namespace sfsat {
namespace fs = std::filesystem;
namespace {

std::string ReplaceAll(std::string s, const std::string& from, const std::string& to) {
  size_t pos = 0;
  while ((pos = s.find(from, pos)) != std::string::npos) {
    s.replace(pos, from.size(), to);
    pos += to.size();
  }
  return s;
}

std::string JoinList(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

bool Contains(const std::vector<std::string>& items, const std::string& s) {
  for (const std::string& i : items) {
    if (i == s) return true;
  }
  return false;
}

Status ParseDoubleMap(const YAML::Node& node, const YamlField& field,
                      std::map<std::string, double>* out) {
  SFSAT_RETURN_IF_ERROR(CheckMap(node, field));
  for (const auto& item : node) {
    double v = 0.0;
    SFSAT_RETURN_IF_ERROR(ReadDouble(item.second, field.Child(item.first.Scalar()), &v));
    (*out)[item.first.Scalar()] = v;
  }
  return Status::Ok();
}

Status ParseAvatar(const YAML::Node& node, const YamlField& field, const std::string& base_dir,
                   AvatarSpec* avatar) {
  if (node.IsScalar()) {  // shorthand: `avatar: builtin:plain`
    avatar->source = node.Scalar();
  } else {
    SFSAT_RETURN_IF_ERROR(CheckKnownKeys(node, field, {"source", "role_map", "params"}));
    SFSAT_RETURN_IF_ERROR(ReadOptional(node, field, "source", &avatar->source));
    SFSAT_RETURN_IF_ERROR(ReadOptional(node, field, "role_map", &avatar->role_map));
    if (node["params"].IsDefined()) {
      SFSAT_RETURN_IF_ERROR(ParseDoubleMap(node["params"], field.Child("params"), &avatar->params));
    }
  }
  const YAML::Node source_node = node.IsScalar() ? node : node["source"];
  const YamlField source_field = node.IsScalar() ? field : field.Child("source");
  if (avatar->source.rfind("builtin:", 0) == 0) {
    if (avatar->source != "builtin:default" && avatar->source != "builtin:plain") {
      return source_field.Error(source_node, "unknown builtin avatar '" + avatar->source +
                                                 "' (expected builtin:default or builtin:plain)");
    }
    if (!avatar->role_map.empty()) {
      return field.Child("role_map")
          .Error(node["role_map"], "builtin avatars use canonical names; no role map");
    }
    return Status::Ok();
  }
  const std::string ext = fs::path(avatar->source).extension().string();
  if (ext != ".glb" && ext != ".gltf") {
    return source_field.Error(source_node,
                              "expected builtin:default, builtin:plain or a .glb / "
                              ".gltf file, got '" +
                                  avatar->source + "'");
  }
  if (!avatar->params.empty()) {
    return field.Child("params").Error(node["params"], "parameters apply to builtin avatars only");
  }
  avatar->source = ResolveScenarioPath(avatar->source, base_dir);
  if (const Status found = CheckRegularFile(avatar->source); !found.ok()) {
    return source_field.Error(source_node, "avatar file not usable: " + found.message());
  }
  if (avatar->role_map.empty()) {
    return field.Child("role_map").Error(node, "a glTF avatar needs a role_map YAML file");
  }
  avatar->role_map = ResolveScenarioPath(avatar->role_map, base_dir);
  if (const Status found = CheckRegularFile(avatar->role_map); !found.ok()) {
    return field.Child("role_map")
        .Error(node["role_map"], "role map not usable: " + found.message());
  }
  return Status::Ok();
}

Status ParseRig(const YAML::Node& node, const YamlField& field, RingRigOptions* rig) {
  SFSAT_RETURN_IF_ERROR(
      CheckKnownKeys(node, field,
                     {"num_cameras", "radius_m", "height_m", "target_in_world", "start_angle_deg",
                      "width", "height", "horizontal_fov_deg", "num_overhead_cameras",
                      "overhead_height_m", "overhead_radius_m"}));
  SFSAT_RETURN_IF_ERROR(ReadOptional(node, field, "num_cameras", &rig->num_cameras));
  SFSAT_RETURN_IF_ERROR(ReadOptional(node, field, "radius_m", &rig->radius_m));
  SFSAT_RETURN_IF_ERROR(ReadOptional(node, field, "height_m", &rig->height_m));
  SFSAT_RETURN_IF_ERROR(ReadOptional(node, field, "target_in_world", &rig->target_in_world));
  SFSAT_RETURN_IF_ERROR(ReadOptional(node, field, "start_angle_deg", &rig->start_angle_deg));
  SFSAT_RETURN_IF_ERROR(ReadOptional(node, field, "width", &rig->width));
  SFSAT_RETURN_IF_ERROR(ReadOptional(node, field, "height", &rig->height));
  SFSAT_RETURN_IF_ERROR(ReadOptional(node, field, "horizontal_fov_deg", &rig->horizontal_fov_deg));
  SFSAT_RETURN_IF_ERROR(
      ReadOptional(node, field, "num_overhead_cameras", &rig->num_overhead_cameras));
  SFSAT_RETURN_IF_ERROR(ReadOptional(node, field, "overhead_height_m", &rig->overhead_height_m));
  SFSAT_RETURN_IF_ERROR(ReadOptional(node, field, "overhead_radius_m", &rig->overhead_radius_m));
  const Status check = rig->Check();
  if (!check.ok()) return field.Error(node, check.message());
  return Status::Ok();
}

Status ParseProtocol(const YAML::Node& node, const YamlField& field, ProtocolMotionSpec* p) {
  SFSAT_RETURN_IF_ERROR(ReadOptional(node, field, "exercise", &p->exercise));
  if (p->exercise.empty()) {
    return field.Child("exercise")
        .Error(node, "missing key (a protocol exercise: " + JoinList(ProtocolExercises()) + ")");
  }
  if (!Contains(ProtocolExercises(), p->exercise)) {
    return field.Child("exercise")
        .Error(node["exercise"], "unknown exercise '" + p->exercise +
                                     "' (expected one of: " + JoinList(ProtocolExercises()) + ")");
  }
  SFSAT_RETURN_IF_ERROR(ReadOptional(node, field, "sway_deg", &p->sway_deg));
  SFSAT_RETURN_IF_ERROR(ReadOptional(node, field, "seed", &p->seed));
  SFSAT_RETURN_IF_ERROR(ReadOptional(node, field, "range_scale", &p->range_scale));
  SFSAT_RETURN_IF_ERROR(
      ReadOptional(node, field, "knee_hip_flexion_deg", &p->knee_hip_flexion_deg));
  SFSAT_RETURN_IF_ERROR(ReadOptional(node, field, "arm_abduction_deg", &p->arm_abduction_deg));
  SFSAT_RETURN_IF_ERROR(ReadOptional(node, field, "leg_abduction_deg", &p->leg_abduction_deg));
  SFSAT_RETURN_IF_ERROR(ReadOptional(node, field, "axis_offset_m", &p->axis_offset_m));
  SFSAT_RETURN_IF_ERROR(
      ReadOptional(node, field, "axis_offset_azimuth_deg", &p->axis_offset_azimuth_deg));
  SFSAT_RETURN_IF_ERROR(ReadOptional(node, field, "deg_per_frame", &p->deg_per_frame));
  return Status::Ok();
}

Status ParseMotion(const YAML::Node& node, const YamlField& field, const std::string& base_dir,
                   uint64_t scenario_seed, MotionSpec* motion) {
  SFSAT_RETURN_IF_ERROR(CheckMap(node, field));
  if (!node["type"].IsDefined()) {
    return field.Child("type").Error(node, "missing key (keyframes, bvh or protocol)");
  }
  SFSAT_RETURN_IF_ERROR(ReadString(node["type"], field.Child("type"), &motion->type));
  if (motion->type == "keyframes") {
    SFSAT_RETURN_IF_ERROR(CheckKnownKeys(node, field, {"type", "path", "script"}));
    const bool has_path = node["path"].IsDefined();
    if (has_path == node["script"].IsDefined()) {
      return field.Error(node,
                         "a keyframes motion needs exactly one of 'path' (a script file) "
                         "or 'script' (inline keyframes)");
    }
    if (has_path) {
      SFSAT_RETURN_IF_ERROR(ReadString(node["path"], field.Child("path"), &motion->path));
      motion->path = ResolveScenarioPath(motion->path, base_dir);
      if (const Status found = CheckRegularFile(motion->path); !found.ok()) {
        return field.Child("path").Error(node["path"], "script not usable: " + found.message());
      }
      SFSAT_ASSIGN_OR_RETURN(motion->inline_script, ReadKeyframeScript(motion->path));
    } else {
      SFSAT_ASSIGN_OR_RETURN(
          motion->inline_script,
          ParseKeyframeScript(node["script"], field.file, field.Child("script").path));
    }
    return Status::Ok();
  }
  if (motion->type == "bvh") {
    SFSAT_RETURN_IF_ERROR(
        CheckKnownKeys(node, field, {"type", "path", "retarget_map", "first_frame"}));
    for (const char* key : {"path", "retarget_map"}) {
      if (!node[key].IsDefined()) {
        return field.Child(key).Error(
            node, std::string("missing key (a BVH motion needs ") +
                      (std::string(key) == "path" ? "the .bvh file" : "a joint map YAML") + ")");
      }
    }
    SFSAT_RETURN_IF_ERROR(ReadString(node["path"], field.Child("path"), &motion->path));
    SFSAT_RETURN_IF_ERROR(
        ReadString(node["retarget_map"], field.Child("retarget_map"), &motion->retarget_map));
    SFSAT_RETURN_IF_ERROR(ReadOptional(node, field, "first_frame", &motion->bvh_first_frame));
    if (motion->bvh_first_frame < 0) {
      return field.Child("first_frame").Error(node["first_frame"], "expected a frame >= 0");
    }
    motion->path = ResolveScenarioPath(motion->path, base_dir);
    motion->retarget_map = ResolveScenarioPath(motion->retarget_map, base_dir);
    // Existence is checked when the motion is generated: a scenario naming third-party
    // data stays readable (and listable) on machines without that data.
    return Status::Ok();
  }
  if (motion->type == "protocol") {
    SFSAT_RETURN_IF_ERROR(
        CheckKnownKeys(node, field,
                       {"type", "exercise", "sway_deg", "seed", "range_scale",
                        "knee_hip_flexion_deg", "arm_abduction_deg", "leg_abduction_deg",
                        "axis_offset_m", "axis_offset_azimuth_deg", "deg_per_frame"}));
    motion->protocol.seed = scenario_seed;
    SFSAT_RETURN_IF_ERROR(ParseProtocol(node, field, &motion->protocol));
    return Status::Ok();
  }
  return field.Child("type").Error(node["type"], "unknown motion type '" + motion->type +
                                                     "' (expected keyframes, bvh or protocol)");
}

}  // namespace

const std::vector<std::string>& NoiseProfiles() {
  static const std::vector<std::string> kProfiles = {"clean", "realistic", "harsh"};
  return kProfiles;
}

const std::vector<std::string>& SuiteRunSteps() {
  static const std::vector<std::string> kSteps = {"render", "model", "track", "evaluate", "report"};
  return kSteps;
}

std::string ScenarioLibraryDir() { return std::string(SFSAT_SOURCE_DIR) + "/scenarios/library"; }

std::string SharedDataDir() {
  const char* env = std::getenv("SFSAT_SHARED_DATA_DIR");
  if (env != nullptr && env[0] != '\0') return env;
  return (fs::path(SFSAT_SOURCE_DIR) / "testdata").lexically_normal().string();
}

std::string ResolveScenarioPath(const std::string& path, const std::string& base_dir) {
  std::string expanded = ReplaceAll(path, "${SHARED_DATA}", SharedDataDir());
  expanded = ReplaceAll(expanded, "${SFSAT_SOURCE}", SFSAT_SOURCE_DIR);
  fs::path p(expanded);
  if (p.is_relative()) p = fs::path(base_dir) / p;
  return p.lexically_normal().string();
}

namespace {
StatusOr<std::string> ResolveInLibrary(const std::string& name_or_path, const char* suffix,
                                       const char* what) {
  if (name_or_path.empty()) return Status::Error(std::string("empty ") + what + " name");
  if (IsRegularFile(name_or_path)) return fs::absolute(name_or_path).lexically_normal().string();
  const fs::path library(ScenarioLibraryDir());
  std::vector<fs::path> tried = {fs::absolute(name_or_path)};
  for (const std::string& candidate :
       {name_or_path + suffix, name_or_path + ".yaml", name_or_path}) {
    const fs::path p = library / candidate;
    tried.push_back(p);
    if (IsRegularFile(p.string())) return p.lexically_normal().string();
  }
  if (IsDirectory(name_or_path)) {
    return Status::Error(std::string(what) + " '" + name_or_path +
                         "': is a directory, expected a YAML file or a library name");
  }
  std::string list;
  for (const fs::path& p : tried) list += (list.empty() ? "" : ", ") + p.string();
  return Status::Error(std::string(what) + " '" + name_or_path + "' not found (looked for " + list +
                       ")");
}
}  // namespace

StatusOr<std::string> ResolveScenario(const std::string& name_or_path) {
  return ResolveInLibrary(name_or_path, ".yaml", "scenario");
}

StatusOr<std::string> ResolveSuite(const std::string& name_or_path) {
  return ResolveInLibrary(name_or_path, "_suite.yaml", "suite");
}

StatusOr<ScenarioSpec> ParseScenario(const YAML::Node& node, const std::string& source_name,
                                     const std::string& base_dir) {
  const YamlField root{source_name, ""};
  try {
    SFSAT_RETURN_IF_ERROR(
        CheckKnownKeys(node, root,
                       {"name", "description", "avatar", "rig", "motion", "num_frames", "fps",
                        "noise_profile", "seed", "lighting"}));
    ScenarioSpec spec;
    spec.source_path = source_name;
    spec.name = fs::path(source_name).stem().string();
    SFSAT_RETURN_IF_ERROR(ReadOptional(node, root, "name", &spec.name));
    SFSAT_RETURN_IF_ERROR(ReadOptional(node, root, "description", &spec.description));
    SFSAT_RETURN_IF_ERROR(ReadOptional(node, root, "seed", &spec.seed));
    if (node["avatar"].IsDefined()) {
      SFSAT_RETURN_IF_ERROR(
          ParseAvatar(node["avatar"], root.Child("avatar"), base_dir, &spec.avatar));
    }
    if (node["rig"].IsDefined()) {
      SFSAT_RETURN_IF_ERROR(ParseRig(node["rig"], root.Child("rig"), &spec.rig));
    }
    if (!node["num_frames"].IsDefined()) {
      return root.Child("num_frames").Error(node, "missing key (the number of frames)");
    }
    SFSAT_RETURN_IF_ERROR(ReadInt(node["num_frames"], root.Child("num_frames"), &spec.num_frames));
    if (spec.num_frames < 1) {
      return root.Child("num_frames").Error(node["num_frames"], "expected at least 1 frame");
    }
    if (spec.num_frames > kMaxScenarioFrames) {
      return root.Child("num_frames")
          .Error(node["num_frames"], "expected at most " + std::to_string(kMaxScenarioFrames) +
                                         " frames, got " + std::to_string(spec.num_frames));
    }
    SFSAT_RETURN_IF_ERROR(ReadOptional(node, root, "fps", &spec.fps));
    if (!(spec.fps > 0)) return root.Child("fps").Error(node["fps"], "expected a frame rate > 0");
    SFSAT_RETURN_IF_ERROR(ReadOptional(node, root, "noise_profile", &spec.noise_profile));
    if (!Contains(NoiseProfiles(), spec.noise_profile)) {
      return root.Child("noise_profile")
          .Error(node["noise_profile"], "unknown noise profile '" + spec.noise_profile +
                                            "' (expected one of: " + JoinList(NoiseProfiles()) +
                                            ")");
    }
    if (node["lighting"].IsDefined()) {
      SFSAT_RETURN_IF_ERROR(
          ParseDoubleMap(node["lighting"], root.Child("lighting"), &spec.lighting));
    }
    if (!node["motion"].IsDefined()) {
      return root.Child("motion").Error(node, "missing key (keyframes, bvh or protocol motion)");
    }
    SFSAT_RETURN_IF_ERROR(
        ParseMotion(node["motion"], root.Child("motion"), base_dir, spec.seed, &spec.motion));
    spec.motion.protocol.num_frames = spec.num_frames;
    if (spec.motion.type == "protocol") {
      const Status check = spec.motion.protocol.Check();
      if (!check.ok()) return root.Child("motion").Error(node["motion"], check.message());
    }
    return spec;
  } catch (const YAML::Exception& e) {
    return Status::Error(source_name + ": malformed scenario: " + e.msg);
  }
}

StatusOr<ScenarioSpec> ReadScenario(const std::string& path) {
  const std::string absolute = fs::absolute(path).lexically_normal().string();
  SFSAT_ASSIGN_OR_RETURN(const YAML::Node node, LoadYamlFile(absolute));
  return ParseScenario(node, absolute, fs::path(absolute).parent_path().string());
}

bool ScenarioOverrides::empty() const {
  return !num_frames && !num_cameras && !width && !height && !fps && !noise_profile && !seed;
}

Status ParseImageSize(const std::string& text, int* width, int* height) {
  const size_t x = text.find('x');
  try {
    if (x == std::string::npos) throw std::invalid_argument("no x");
    size_t used_w = 0, used_h = 0;
    const std::string ws = text.substr(0, x), hs = text.substr(x + 1);
    const int w = std::stoi(ws, &used_w), h = std::stoi(hs, &used_h);
    if (used_w != ws.size() || used_h != hs.size() || w < 1 || h < 1) {
      throw std::invalid_argument("bad");
    }
    *width = w;
    *height = h;
    return Status::Ok();
  } catch (const std::exception&) {
    return Status::Error("image size '" + text + "': expected WIDTHxHEIGHT, e.g. 320x240");
  }
}

Status ApplyOverrides(const ScenarioOverrides& o, ScenarioSpec* spec) {
  const std::string prefix = spec->source_path + ": override ";
  if (o.num_frames) {
    if (*o.num_frames < 1) return Status::Error(prefix + "frames: expected at least 1 frame");
    if (*o.num_frames > kMaxScenarioFrames) {
      return Status::Error(prefix + "frames: expected at most " +
                           std::to_string(kMaxScenarioFrames) + " frames");
    }
    spec->num_frames = *o.num_frames;
    spec->motion.protocol.num_frames = *o.num_frames;
  }
  if (o.num_cameras) {
    if (*o.num_cameras < 1) return Status::Error(prefix + "cameras: expected at least 1 camera");
    spec->rig.num_cameras = *o.num_cameras;
    const Status rig = spec->rig.Check();
    if (!rig.ok()) return Status::Error(prefix + "cameras: " + rig.message());
  }
  if (o.width.has_value() != o.height.has_value()) {
    return Status::Error(prefix + "size: give both width and height");
  }
  if (o.width) {
    if (*o.width < 1 || *o.height < 1) return Status::Error(prefix + "size: expected positive");
    spec->rig.width = *o.width;
    spec->rig.height = *o.height;
  }
  if (o.fps) {
    if (!(*o.fps > 0)) return Status::Error(prefix + "fps: expected a frame rate > 0");
    spec->fps = *o.fps;
  }
  if (o.noise_profile) {
    if (!Contains(NoiseProfiles(), *o.noise_profile)) {
      return Status::Error(prefix + "noise_profile: unknown noise profile '" + *o.noise_profile +
                           "' (expected one of: " + JoinList(NoiseProfiles()) + ")");
    }
    spec->noise_profile = *o.noise_profile;
  }
  if (o.seed) spec->seed = *o.seed;
  const Status check = spec->rig.Check();
  if (!check.ok()) return Status::Error(prefix + "rig: " + check.message());
  if (spec->motion.type == "protocol") {
    const Status p = spec->motion.protocol.Check();
    if (!p.ok()) return Status::Error(prefix + "motion: " + p.message());
  }
  return Status::Ok();
}

nlohmann::json ScenarioToJson(const ScenarioSpec& spec) {
  nlohmann::json j;
  j["name"] = spec.name;
  j["description"] = spec.description;
  j["source_path"] = spec.source_path;
  j["num_frames"] = spec.num_frames;
  j["fps"] = spec.fps;
  j["noise_profile"] = spec.noise_profile;
  j["seed"] = spec.seed;
  j["avatar"] = {{"source", spec.avatar.source}, {"role_map", spec.avatar.role_map}};
  j["avatar"]["params"] = nlohmann::json::object();
  for (const auto& [k, v] : spec.avatar.params) j["avatar"]["params"][k] = v;
  const RingRigOptions& r = spec.rig;
  j["rig"] = {
      {"num_cameras", r.num_cameras},
      {"radius_m", r.radius_m},
      {"height_m", r.height_m},
      {"target_in_world", {r.target_in_world.x(), r.target_in_world.y(), r.target_in_world.z()}},
      {"start_angle_deg", r.start_angle_deg},
      {"width", r.width},
      {"height", r.height},
      {"horizontal_fov_deg", r.horizontal_fov_deg},
      {"num_overhead_cameras", r.num_overhead_cameras},
      {"overhead_height_m", r.overhead_height_m},
      {"overhead_radius_m", r.overhead_radius_m}};
  j["lighting"] = nlohmann::json::object();
  for (const auto& [k, v] : spec.lighting) j["lighting"][k] = v;
  nlohmann::json m;
  m["type"] = spec.motion.type;
  if (spec.motion.type == "keyframes") {
    if (!spec.motion.path.empty()) m["path"] = spec.motion.path;
    m["script"] = KeyframeScriptToJson(spec.motion.inline_script);
  } else if (spec.motion.type == "bvh") {
    m["path"] = spec.motion.path;
    m["retarget_map"] = spec.motion.retarget_map;
    m["first_frame"] = spec.motion.bvh_first_frame;
  } else if (spec.motion.type == "protocol") {
    const ProtocolMotionSpec& p = spec.motion.protocol;
    m["exercise"] = p.exercise;
    m["num_frames"] = p.num_frames;
    m["sway_deg"] = p.sway_deg;
    m["seed"] = p.seed;
    m["range_scale"] = p.range_scale;
    m["knee_hip_flexion_deg"] = p.knee_hip_flexion_deg;
    m["arm_abduction_deg"] = p.arm_abduction_deg;
    m["leg_abduction_deg"] = p.leg_abduction_deg;
    m["axis_offset_m"] = p.axis_offset_m;
    m["axis_offset_azimuth_deg"] = p.axis_offset_azimuth_deg;
    m["deg_per_frame"] = p.deg_per_frame;
  }
  j["motion"] = m;
  return j;
}

StatusOr<std::vector<SkeletonPose>> GenerateMotion(const ScenarioSpec& spec,
                                                   const Skeleton& avatar_skeleton,
                                                   nlohmann::json* import_report,
                                                   std::string* import_text) {
  const std::string prefix = spec.source_path + ": motion";
  std::vector<SkeletonPose> poses;
  if (spec.motion.type == "keyframes") {
    auto sampled =
        SampleKeyframeScript(spec.motion.inline_script, avatar_skeleton, spec.num_frames, spec.fps);
    if (!sampled.ok()) return sampled.status().WithContext(prefix);
    poses = std::move(sampled).value();
  } else if (spec.motion.type == "protocol") {
    ProtocolMotionSpec protocol = spec.motion.protocol;
    protocol.num_frames = spec.num_frames;
    auto generated = GenerateProtocolMotion(protocol, avatar_skeleton);
    if (!generated.ok()) return generated.status().WithContext(prefix);
    poses = std::move(generated).value();
  } else if (spec.motion.type == "bvh") {
    if (const Status found = CheckRegularFile(spec.motion.path); !found.ok()) {
      return Status::Error(prefix + ".path: BVH file not usable: " + found.message() +
                           " (third-party data lives in ${SHARED_DATA} = " + SharedDataDir() +
                           "; set SFSAT_SHARED_DATA_DIR to move it)");
    }
    SFSAT_ASSIGN_OR_RETURN(const BvhMotion bvh, ReadBvh(spec.motion.path));
    SFSAT_ASSIGN_OR_RETURN(RetargetOptions options, ReadRetargetMap(spec.motion.retarget_map));
    options.first_frame = spec.motion.bvh_first_frame;
    options.num_frames = spec.num_frames;
    options.target_fps = spec.fps;
    RetargetSummary summary;
    auto retargeted = RetargetBvh(bvh, avatar_skeleton, options, &summary);
    if (!retargeted.ok()) {
      return retargeted.status().WithContext(prefix + " (retarget map " + spec.motion.retarget_map +
                                             ")");
    }
    poses = std::move(retargeted).value();
    if (import_report) *import_report = RetargetSummaryToJson(summary);
    if (import_text) *import_text = DescribeRetargetSummary(summary);
  } else {
    return Status::Error(prefix + ".type: unknown motion type '" + spec.motion.type + "'");
  }
  if (static_cast<int>(poses.size()) != spec.num_frames) {
    return Status::Error(prefix + ": produced " + std::to_string(poses.size()) +
                         " frames, the scenario asks for num_frames = " +
                         std::to_string(spec.num_frames) + " (is the clip long enough?)");
  }
  return poses;
}

StatusOr<SuiteSpec> ReadSuite(const std::string& path) {
  const std::string absolute = fs::absolute(path).lexically_normal().string();
  SFSAT_ASSIGN_OR_RETURN(const YAML::Node node, LoadYamlFile(absolute));
  const YamlField root{absolute, ""};
  const std::string base_dir = fs::path(absolute).parent_path().string();
  try {
    SFSAT_RETURN_IF_ERROR(CheckKnownKeys(
        node, root,
        {"name", "description", "modeling", "motions", "runs", "ablations", "overrides"}));
    SuiteSpec suite;
    suite.source_path = absolute;
    suite.name = fs::path(absolute).stem().string();
    SFSAT_RETURN_IF_ERROR(ReadOptional(node, root, "name", &suite.name));
    SFSAT_RETURN_IF_ERROR(ReadOptional(node, root, "description", &suite.description));
    if (!node["modeling"].IsDefined() && !node["motions"].IsDefined()) {
      return root.Error(node, "a suite needs 'modeling' and/or 'motions' (lists of scenarios)");
    }
    for (const char* key : {"modeling", "motions"}) {
      std::vector<std::string> names;
      SFSAT_RETURN_IF_ERROR(ReadOptional(node, root, key, &names));
      std::vector<std::string>& out =
          std::string(key) == "modeling" ? suite.modeling : suite.motions;
      for (size_t i = 0; i < names.size(); ++i) {
        // Relative to the suite file first, then the library.
        const fs::path local = fs::path(ResolveScenarioPath(names[i], base_dir));
        std::string resolved;
        if (IsRegularFile(local.string())) {
          resolved = local.string();
        } else {
          auto lib = ResolveScenario(names[i]);
          if (!lib.ok()) {
            return root.Child(key).Index(static_cast<int>(i)).Error(node[key][i], lib.message());
          }
          resolved = *lib;
        }
        out.push_back(resolved);
      }
    }
    suite.scenario_paths = suite.modeling;
    suite.scenario_paths.insert(suite.scenario_paths.end(), suite.motions.begin(),
                                suite.motions.end());
    if (node["runs"].IsDefined()) {
      SFSAT_RETURN_IF_ERROR(ReadStringList(node["runs"], root.Child("runs"), &suite.runs));
      for (size_t i = 0; i < suite.runs.size(); ++i) {
        if (!Contains(SuiteRunSteps(), suite.runs[i])) {
          return root.Child("runs")
              .Index(static_cast<int>(i))
              .Error(node["runs"][i], "unknown run step '" + suite.runs[i] +
                                          "' (expected one of: " + JoinList(SuiteRunSteps()) + ")");
        }
      }
    }
    if (node["ablations"].IsDefined()) {
      const YamlField af = root.Child("ablations");
      SFSAT_RETURN_IF_ERROR(CheckMap(node["ablations"], af));
      for (const auto& item : node["ablations"]) {
        const std::string name = item.first.Scalar();
        SFSAT_RETURN_IF_ERROR(CheckMap(item.second, af.Child(name)));
        for (const auto& opt : item.second) {
          std::string value;
          SFSAT_RETURN_IF_ERROR(
              ReadString(opt.second, af.Child(name).Child(opt.first.Scalar()), &value));
          suite.ablations[name][opt.first.Scalar()] = value;
        }
      }
    }
    if (node["overrides"].IsDefined()) {
      const YAML::Node o = node["overrides"];
      const YamlField of = root.Child("overrides");
      SFSAT_RETURN_IF_ERROR(CheckKnownKeys(
          o, of, {"num_frames", "num_cameras", "width", "height", "fps", "noise_profile", "seed"}));
      int v = 0;
      double d = 0;
      uint64_t s = 0;
      std::string str;
      if (o["num_frames"].IsDefined()) {
        SFSAT_RETURN_IF_ERROR(ReadInt(o["num_frames"], of.Child("num_frames"), &v));
        suite.overrides.num_frames = v;
      }
      if (o["num_cameras"].IsDefined()) {
        SFSAT_RETURN_IF_ERROR(ReadInt(o["num_cameras"], of.Child("num_cameras"), &v));
        suite.overrides.num_cameras = v;
      }
      if (o["width"].IsDefined() != o["height"].IsDefined()) {
        return of.Error(o, "give both width and height");
      }
      if (o["width"].IsDefined()) {
        SFSAT_RETURN_IF_ERROR(ReadInt(o["width"], of.Child("width"), &v));
        suite.overrides.width = v;
        SFSAT_RETURN_IF_ERROR(ReadInt(o["height"], of.Child("height"), &v));
        suite.overrides.height = v;
      }
      if (o["fps"].IsDefined()) {
        SFSAT_RETURN_IF_ERROR(ReadDouble(o["fps"], of.Child("fps"), &d));
        suite.overrides.fps = d;
      }
      if (o["noise_profile"].IsDefined()) {
        SFSAT_RETURN_IF_ERROR(ReadString(o["noise_profile"], of.Child("noise_profile"), &str));
        if (!Contains(NoiseProfiles(), str)) {
          return of.Child("noise_profile")
              .Error(o["noise_profile"], "unknown noise profile '" + str + "' (expected one of: " +
                                             JoinList(NoiseProfiles()) + ")");
        }
        suite.overrides.noise_profile = str;
      }
      if (o["seed"].IsDefined()) {
        SFSAT_RETURN_IF_ERROR(ReadUint64(o["seed"], of.Child("seed"), &s));
        suite.overrides.seed = s;
      }
    }
    return suite;
  } catch (const YAML::Exception& e) {
    return Status::Error(absolute + ": malformed suite: " + e.msg);
  }
}

nlohmann::json SuiteToJson(const SuiteSpec& suite) {
  nlohmann::json j;
  j["name"] = suite.name;
  j["description"] = suite.description;
  j["source_path"] = suite.source_path;
  j["modeling"] = suite.modeling;
  j["motions"] = suite.motions;
  j["runs"] = suite.runs;
  j["ablations"] = nlohmann::json::object();
  for (const auto& [name, opts] : suite.ablations) {
    for (const auto& [k, v] : opts) j["ablations"][name][k] = v;
  }
  nlohmann::json o = nlohmann::json::object();
  if (suite.overrides.num_frames) o["num_frames"] = *suite.overrides.num_frames;
  if (suite.overrides.num_cameras) o["num_cameras"] = *suite.overrides.num_cameras;
  if (suite.overrides.width) o["width"] = *suite.overrides.width;
  if (suite.overrides.height) o["height"] = *suite.overrides.height;
  if (suite.overrides.fps) o["fps"] = *suite.overrides.fps;
  if (suite.overrides.noise_profile) o["noise_profile"] = *suite.overrides.noise_profile;
  if (suite.overrides.seed) o["seed"] = *suite.overrides.seed;
  j["overrides"] = o;
  return j;
}

}  // namespace sfsat
