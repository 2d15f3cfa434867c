#include "scenarios/motion/keyframe_script.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/geometry/rotation.h"
#include "core/skeleton/body_model.h"
#include "core/skeleton/pose_builder.h"
#include "scenarios/util/yaml_fields.h"

namespace sfsat {
namespace {

// Parses `[x, y, z]` (intrinsic XYZ Euler, degrees) or `{axis: [...], angle_deg: a}`.
Status ParseRotationDeg(const YAML::Node& node, const YamlField& field, Eigen::Quaterniond* out) {
  if (node.IsSequence()) {
    Eigen::Vector3d xyz;
    SFSAT_RETURN_IF_ERROR(ReadVector3(node, field, &xyz));
    *out = RotationFromEulerXyzDeg(xyz);
    return Status::Ok();
  }
  if (node.IsMap()) {
    SFSAT_RETURN_IF_ERROR(CheckKnownKeys(node, field, {"axis", "angle_deg"}));
    if (!node["axis"].IsDefined() || !node["angle_deg"].IsDefined()) {
      return field.Error(node, "expected both 'axis' and 'angle_deg'");
    }
    Eigen::Vector3d axis;
    double angle_deg = 0.0;
    SFSAT_RETURN_IF_ERROR(ReadVector3(node["axis"], field.Child("axis"), &axis));
    SFSAT_RETURN_IF_ERROR(ReadDouble(node["angle_deg"], field.Child("angle_deg"), &angle_deg));
    if (axis.norm() < 1e-9) return field.Child("axis").Error(node["axis"], "axis must not be zero");
    *out = RotationFromAxisAngleDeg(axis, angle_deg);
    return Status::Ok();
  }
  return field.Error(node,
                     "expected a rotation: [x_deg, y_deg, z_deg] or {axis: [x, y, z], "
                     "angle_deg: a}, got " +
                         DescribeYamlNode(node));
}

Status ParseRotationMap(const YAML::Node& node, const YamlField& field, bool roles,
                        std::map<std::string, Eigen::Quaterniond>* out) {
  SFSAT_RETURN_IF_ERROR(CheckMap(node, field));
  for (const auto& item : node) {
    const std::string name = item.first.Scalar();
    const YamlField child = field.Child(name);
    if (roles && !IsCanonicalRole(name)) {
      std::string list;
      for (const std::string& r : CanonicalRoles()) list += (list.empty() ? "" : ", ") + r;
      return child.Error(item.first, "unknown role '" + name + "' (expected one of: " + list +
                                         "; use joints_deg for an avatar's own joint names)");
    }
    Eigen::Quaterniond q;
    SFSAT_RETURN_IF_ERROR(ParseRotationDeg(item.second, child, &q));
    (*out)[name] = q;
  }
  return Status::Ok();
}

Status ParseKeyframe(const YAML::Node& node, const YamlField& field, double script_fps,
                     Ease default_ease, Keyframe* key, bool* uses_frames, bool* uses_seconds) {
  SFSAT_RETURN_IF_ERROR(
      CheckKnownKeys(node, field,
                     {"time_s", "frame", "ease", "hold_s", "hold_frames", "rest", "rotations_deg",
                      "joints_deg", "root_translation_m", "root_rotation_deg", "comment"}));
  const bool has_time = node["time_s"].IsDefined();
  const bool has_frame = node["frame"].IsDefined();
  if (has_time == has_frame) {
    return field.Error(node, "expected exactly one of 'time_s' (seconds) or 'frame' (index)");
  }
  if (node["hold_s"].IsDefined() && node["hold_frames"].IsDefined()) {
    return field.Error(node, "expected at most one of 'hold_s' or 'hold_frames'");
  }
  // Times and holds in seconds when the script has an fps or uses seconds; in frames
  // otherwise (converted with the sampling fps later).
  auto read_time = [&](const char* seconds_key, const char* frames_key, double* out) -> Status {
    if (node[seconds_key].IsDefined()) {
      SFSAT_RETURN_IF_ERROR(ReadDouble(node[seconds_key], field.Child(seconds_key), out));
      *uses_seconds = true;
    } else if (node[frames_key].IsDefined()) {
      SFSAT_RETURN_IF_ERROR(ReadDouble(node[frames_key], field.Child(frames_key), out));
      if (script_fps > 0) {
        *out /= script_fps;
      } else {
        *uses_frames = true;
      }
    }
    return Status::Ok();
  };
  SFSAT_RETURN_IF_ERROR(read_time("time_s", "frame", &key->time));
  SFSAT_RETURN_IF_ERROR(read_time("hold_s", "hold_frames", &key->hold));
  if (key->time < 0) {
    return field.Child(has_time ? "time_s" : "frame")
        .Error(node[has_time ? "time_s" : "frame"], "expected a time >= 0");
  }
  if (key->hold < 0) {
    const char* k = node["hold_s"].IsDefined() ? "hold_s" : "hold_frames";
    return field.Child(k).Error(node[k], "expected a hold >= 0");
  }
  key->ease = default_ease;
  if (node["ease"].IsDefined()) {
    std::string ease;
    SFSAT_RETURN_IF_ERROR(ReadString(node["ease"], field.Child("ease"), &ease));
    if (!ParseEase(ease, &key->ease)) {
      return field.Child("ease").Error(
          node["ease"], "unknown ease '" + ease + "' (expected smooth, in_out, in, out or linear)");
    }
  }
  SFSAT_RETURN_IF_ERROR(ReadOptional(node, field, "rest", &key->rest));
  if (node["rotations_deg"].IsDefined()) {
    SFSAT_RETURN_IF_ERROR(ParseRotationMap(node["rotations_deg"], field.Child("rotations_deg"),
                                           /*roles=*/true, &key->role_rotations));
  }
  if (node["joints_deg"].IsDefined()) {
    SFSAT_RETURN_IF_ERROR(ParseRotationMap(node["joints_deg"], field.Child("joints_deg"),
                                           /*roles=*/false, &key->joint_rotations));
  }
  if (node["root_translation_m"].IsDefined()) {
    Eigen::Vector3d t;
    SFSAT_RETURN_IF_ERROR(
        ReadVector3(node["root_translation_m"], field.Child("root_translation_m"), &t));
    key->root_translation_m = t;
  }
  if (node["root_rotation_deg"].IsDefined()) {
    Eigen::Quaterniond q;
    SFSAT_RETURN_IF_ERROR(
        ParseRotationDeg(node["root_rotation_deg"], field.Child("root_rotation_deg"), &q));
    key->root_rotation = q;
  }
  return Status::Ok();
}

// One key of a channel-resolved script: complete values for every channel.
struct ResolvedKey {
  double time_s = 0.0;
  Ease ease = Ease::kSmooth;
  bool hold_end = false;                      // the segment arriving here is a hold (constant)
  std::vector<Eigen::Quaterniond> rotations;  // per channel
  Eigen::Vector3d root_translation = Eigen::Vector3d::Zero();
};

// Whether the velocity at key k may be non-zero (Catmull-Rom) or must be zero.
bool SmoothThrough(const std::vector<ResolvedKey>& keys, size_t k) {
  if (k == 0 || k + 1 >= keys.size()) return false;
  if (keys[k].hold_end || keys[k + 1].hold_end) return false;
  return keys[k].ease == Ease::kSmooth && keys[k + 1].ease == Ease::kSmooth;
}

// Catmull-Rom velocity limited so that a channel does not overshoot its keys
// (Fritsch-Carlson style): zero where the key is a turning point or one neighbouring
// segment does not move (a channel that a keyframe leaves unchanged), and at most
// three times either neighbouring secant speed. Without this a knee that straightens
// between two bends would pass through straight into hyperextension.
Eigen::Vector3d LimitedVelocity(const Eigen::Vector3d& velocity, const Eigen::Vector3d& arc_prev,
                                double h_prev, const Eigen::Vector3d& arc_next, double h_next) {
  if (arc_prev.dot(arc_next) <= 1e-12 * (1.0 + arc_prev.norm() * arc_next.norm())) {
    return Eigen::Vector3d::Zero();
  }
  const double limit = 3.0 * std::min(arc_prev.norm() / h_prev, arc_next.norm() / h_next);
  const double speed = velocity.norm();
  return speed > limit ? Eigen::Vector3d(velocity * (limit / speed)) : velocity;
}

}  // namespace

Eigen::Quaterniond RotationFromEulerXyzDeg(const Eigen::Vector3d& xyz_deg) {
  const Eigen::Quaterniond rx(Eigen::AngleAxisd(DegToRad(xyz_deg.x()), Eigen::Vector3d::UnitX()));
  const Eigen::Quaterniond ry(Eigen::AngleAxisd(DegToRad(xyz_deg.y()), Eigen::Vector3d::UnitY()));
  const Eigen::Quaterniond rz(Eigen::AngleAxisd(DegToRad(xyz_deg.z()), Eigen::Vector3d::UnitZ()));
  return (rx * ry * rz).normalized();
}

Eigen::Quaterniond RotationFromAxisAngleDeg(const Eigen::Vector3d& axis, double angle_deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(DegToRad(angle_deg), axis.normalized())).normalized();
}

Status KeyframeScript::Check() const {
  const std::string prefix = source_name.empty() ? std::string("keyframe script") : source_name;
  if (keyframes.empty())
    return Status::Error(prefix + ": keyframes: expected at least one keyframe");
  const char* unit = time_unit == KeyTimeUnit::kSeconds ? "s" : " frames";
  for (size_t i = 0; i < keyframes.size(); ++i) {
    const Keyframe& k = keyframes[i];
    const std::string where = prefix + ": keyframes[" + std::to_string(i) + "]";
    if (!(k.time >= 0)) return Status::Error(where + ": expected a time >= 0");
    if (!(k.hold >= 0)) return Status::Error(where + ": expected a hold >= 0");
    for (const auto& [role, q] : k.role_rotations) {
      if (!IsCanonicalRole(role)) {
        return Status::Error(where + ".rotations_deg." + role + ": unknown role '" + role + "'");
      }
    }
    if (i > 0) {
      const Keyframe& prev = keyframes[i - 1];
      const double earliest = prev.time + prev.hold;
      if (!(k.time > earliest)) {
        return Status::Error(where + ": time " + std::to_string(k.time) + unit +
                             " is not after the previous keyframe (time " +
                             std::to_string(prev.time) + unit + " + hold " +
                             std::to_string(prev.hold) + unit +
                             "); keyframe times must strictly increase");
      }
    }
  }
  return Status::Ok();
}

double KeyframeScript::EndTimeS(double fps) const {
  if (keyframes.empty()) return 0.0;
  const double end = keyframes.back().time + keyframes.back().hold;
  return time_unit == KeyTimeUnit::kSeconds ? end : end / fps;
}

StatusOr<KeyframeScript> ParseKeyframeScript(const YAML::Node& node, const std::string& source_name,
                                             const std::string& field_prefix) {
  const YamlField root{source_name, field_prefix};
  try {
    SFSAT_RETURN_IF_ERROR(
        CheckKnownKeys(node, root, {"name", "description", "fps", "ease", "keyframes"}));
    KeyframeScript script;
    script.source_name = source_name;
    SFSAT_RETURN_IF_ERROR(ReadOptional(node, root, "name", &script.name));
    SFSAT_RETURN_IF_ERROR(ReadOptional(node, root, "description", &script.description));
    double fps = 0.0;
    SFSAT_RETURN_IF_ERROR(ReadOptional(node, root, "fps", &fps));
    if (node["fps"].IsDefined() && !(fps > 0)) {
      return root.Child("fps").Error(node["fps"], "expected a frame rate > 0");
    }
    Ease default_ease = Ease::kSmooth;
    if (node["ease"].IsDefined()) {
      std::string ease;
      SFSAT_RETURN_IF_ERROR(ReadString(node["ease"], root.Child("ease"), &ease));
      if (!ParseEase(ease, &default_ease)) {
        return root.Child("ease").Error(
            node["ease"],
            "unknown ease '" + ease + "' (expected smooth, in_out, in, out or linear)");
      }
    }
    const YAML::Node keys = node["keyframes"];
    const YamlField keys_field = root.Child("keyframes");
    if (!keys.IsDefined()) return keys_field.Error(node, "missing key (a list of keyframes)");
    if (!keys.IsSequence() || keys.size() == 0) {
      return keys_field.Error(
          keys, "expected a non-empty sequence of keyframes, got " + DescribeYamlNode(keys));
    }
    bool uses_frames = false, uses_seconds = false;
    for (size_t i = 0; i < keys.size(); ++i) {
      Keyframe key;
      const YamlField key_field = keys_field.Index(static_cast<int>(i));
      SFSAT_RETURN_IF_ERROR(
          ParseKeyframe(keys[i], key_field, fps, default_ease, &key, &uses_frames, &uses_seconds));
      if (uses_frames && uses_seconds) {
        return key_field.Error(keys[i],
                               "mixes seconds (time_s, hold_s) and frames (frame, hold_frames) "
                               "without a script 'fps' to convert them");
      }
      script.keyframes.push_back(std::move(key));
    }
    script.time_unit = uses_frames ? KeyTimeUnit::kFrames : KeyTimeUnit::kSeconds;
    // Name the offending keyframe with its YAML line as well.
    for (size_t i = 1; i < script.keyframes.size(); ++i) {
      const Keyframe& prev = script.keyframes[i - 1];
      const Keyframe& k = script.keyframes[i];
      if (!(k.time > prev.time + prev.hold)) {
        const YAML::Node kn = keys[i];
        const char* key_name = kn["time_s"].IsDefined() ? "time_s" : "frame";
        return keys_field.Index(static_cast<int>(i))
            .Child(key_name)
            .Error(kn[key_name], "time " + std::to_string(k.time) +
                                     " is not after the previous keyframe's time " +
                                     std::to_string(prev.time) +
                                     (prev.hold > 0 ? " + hold " + std::to_string(prev.hold) : "") +
                                     "; keyframe times must strictly increase");
      }
    }
    SFSAT_RETURN_IF_ERROR(script.Check());
    return script;
  } catch (const YAML::Exception& e) {
    return Status::Error(source_name + ": " + (field_prefix.empty() ? "document" : field_prefix) +
                         ": malformed keyframe script: " + e.msg);
  }
}

StatusOr<KeyframeScript> ReadKeyframeScript(const std::string& path) {
  SFSAT_ASSIGN_OR_RETURN(const YAML::Node node, LoadYamlFile(path));
  return ParseKeyframeScript(node, path);
}

namespace {

// The animated channels: every joint any keyframe mentions, plus the root
// (root rotation), and each keyframe's joint rotations by joint index.
struct KeyChannels {
  std::vector<int> joints;  // ascending; channel c animates joint joints[c]
  std::vector<std::map<int, Eigen::Quaterniond>> key_joint_values;  // per keyframe
  // Channel index of the root rotation: one past the joint channels.
  int root_rotation_channel() const { return static_cast<int>(joints.size()); }
};

StatusOr<KeyChannels> ResolveChannels(const KeyframeScript& script, const Skeleton& skeleton,
                                      const std::string& prefix) {
  KeyChannels channels;
  channels.key_joint_values.resize(script.keyframes.size());
  std::set<int> channel_joints = {0};
  for (size_t i = 0; i < script.keyframes.size(); ++i) {
    const Keyframe& k = script.keyframes[i];
    std::map<int, Eigen::Quaterniond>& values = channels.key_joint_values[i];
    const std::string where = prefix + ": keyframes[" + std::to_string(i) + "]";
    for (const auto& [role, q] : k.role_rotations) {
      const int j = skeleton.FindRole(role);
      if (j < 0) {
        return Status::Error(where + ".rotations_deg." + role + ": role '" + role +
                             "' is not mapped to any joint of the skeleton");
      }
      values[j] = q;
      channel_joints.insert(j);
    }
    for (const auto& [name, q] : k.joint_rotations) {
      const int j = skeleton.FindJoint(name);
      if (j < 0) {
        return Status::Error(where + ".joints_deg." + name + ": the skeleton has no joint '" +
                             name + "'");
      }
      if (values.count(j)) {
        return Status::Error(where + ".joints_deg." + name + ": joint '" + name +
                             "' is also given through its role in rotations_deg");
      }
      values[j] = q;
      channel_joints.insert(j);
    }
  }
  channels.joints.assign(channel_joints.begin(), channel_joints.end());
  return channels;
}

// Keys in seconds with every channel's value: channels a keyframe leaves out
// carry over (or return to rest after a `rest` keyframe), and a hold adds a
// constant segment.
std::vector<ResolvedKey> ResolveKeys(const KeyframeScript& script, const KeyChannels& channels,
                                     double fps) {
  const double to_seconds = script.time_unit == KeyTimeUnit::kSeconds ? 1.0 : 1.0 / fps;
  const size_t num_joint_channels = channels.joints.size();
  std::vector<ResolvedKey> keys;
  std::vector<Eigen::Quaterniond> current(num_joint_channels + 1, Eigen::Quaterniond::Identity());
  Eigen::Vector3d current_translation = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < script.keyframes.size(); ++i) {
    const Keyframe& k = script.keyframes[i];
    if (k.rest) {
      std::fill(current.begin(), current.end(), Eigen::Quaterniond::Identity());
      current_translation.setZero();
    }
    const std::map<int, Eigen::Quaterniond>& values = channels.key_joint_values[i];
    for (size_t c = 0; c < num_joint_channels; ++c) {
      auto it = values.find(channels.joints[c]);
      if (it != values.end()) current[c] = it->second;
    }
    if (k.root_rotation) current[channels.root_rotation_channel()] = *k.root_rotation;
    if (k.root_translation_m) current_translation = *k.root_translation_m;
    ResolvedKey key;
    key.time_s = k.time * to_seconds;
    key.ease = k.ease;
    key.rotations = current;
    key.root_translation = current_translation;
    // Consecutive quaternions on the same hemisphere keep slerp on the short arc.
    if (!keys.empty()) {
      for (size_t c = 0; c < key.rotations.size(); ++c) {
        if (key.rotations[c].dot(keys.back().rotations[c]) < 0) {
          key.rotations[c].coeffs() *= -1.0;
        }
      }
    }
    keys.push_back(key);
    if (k.hold > 0) {
      ResolvedKey hold = key;
      hold.time_s = (k.time + k.hold) * to_seconds;
      hold.hold_end = true;
      keys.push_back(hold);
    }
  }
  return keys;
}

// Velocities at the keys, per rotation channel and of the root translation:
// limited Catmull-Rom where the motion runs smoothly through a key, else zero.
struct KeyVelocities {
  std::vector<std::vector<Eigen::Vector3d>> angular;  // [key][channel]
  std::vector<Eigen::Vector3d> linear;                // [key]
};

KeyVelocities ComputeKeyVelocities(const std::vector<ResolvedKey>& keys, size_t num_rot) {
  KeyVelocities v;
  v.angular.assign(keys.size(), std::vector<Eigen::Vector3d>(num_rot, Eigen::Vector3d::Zero()));
  v.linear.assign(keys.size(), Eigen::Vector3d::Zero());
  for (size_t k = 0; k < keys.size(); ++k) {
    if (!SmoothThrough(keys, k)) continue;
    const double h_prev = keys[k].time_s - keys[k - 1].time_s;
    const double h_next = keys[k + 1].time_s - keys[k].time_s;
    for (size_t c = 0; c < num_rot; ++c) {
      v.angular[k][c] = LimitedVelocity(
          CatmullRomAngularVelocity(keys[k - 1].rotations[c], keys[k].rotations[c],
                                    keys[k + 1].rotations[c], keys[k - 1].time_s,
                                    keys[k + 1].time_s),
          WorldRotationVector(keys[k - 1].rotations[c], keys[k].rotations[c]), h_prev,
          WorldRotationVector(keys[k].rotations[c], keys[k + 1].rotations[c]), h_next);
    }
    v.linear[k] = LimitedVelocity(
        CatmullRomVelocity(keys[k - 1].root_translation, keys[k + 1].root_translation,
                           keys[k - 1].time_s, keys[k + 1].time_s),
        keys[k].root_translation - keys[k - 1].root_translation, h_prev,
        keys[k + 1].root_translation - keys[k].root_translation, h_next);
  }
  return v;
}

// The channels at time t: constant before the first and after the last key,
// else within segment *segment (advanced to t; t does not decrease between
// calls): held, Hermite (smooth ease) or eased slerp and lerp.
void InterpolateKeys(const std::vector<ResolvedKey>& keys, const KeyVelocities& velocities,
                     double t, size_t* segment, std::vector<Eigen::Quaterniond>* rot,
                     Eigen::Vector3d* translation) {
  const size_t num_rot = rot->size();
  if (t <= keys.front().time_s) {
    *rot = keys.front().rotations;
    *translation = keys.front().root_translation;
    return;
  }
  if (t >= keys.back().time_s) {
    *rot = keys.back().rotations;
    *translation = keys.back().root_translation;
    return;
  }
  while (*segment + 1 < keys.size() && keys[*segment + 1].time_s <= t) ++*segment;
  const size_t i = *segment;
  const ResolvedKey& a = keys[i];
  const ResolvedKey& b = keys[i + 1];
  const double duration = b.time_s - a.time_s;
  const double u = (t - a.time_s) / duration;
  if (b.hold_end) {
    *rot = a.rotations;
    *translation = a.root_translation;
  } else if (b.ease == Ease::kSmooth) {
    for (size_t c = 0; c < num_rot; ++c) {
      (*rot)[c] = HermiteSlerp(a.rotations[c], velocities.angular[i][c], b.rotations[c],
                               velocities.angular[i + 1][c], duration, u);
    }
    *translation = HermiteLerp(a.root_translation, velocities.linear[i], b.root_translation,
                               velocities.linear[i + 1], duration, u);
  } else {
    const double s = EaseTiming(b.ease, u);
    for (size_t c = 0; c < num_rot; ++c)
      (*rot)[c] = SlerpShortest(a.rotations[c], b.rotations[c], s);
    *translation = a.root_translation + s * (b.root_translation - a.root_translation);
  }
}

}  // namespace

StatusOr<std::vector<WorldAxesPose>> SampleKeyframeScriptInWorldAxes(const KeyframeScript& script,
                                                                     const Skeleton& skeleton,
                                                                     int num_frames, double fps) {
  const std::string prefix =
      script.source_name.empty() ? std::string("keyframe script") : script.source_name;
  if (num_frames < 0) return Status::Error(prefix + ": num_frames must be >= 0");
  if (!(fps > 0)) return Status::Error(prefix + ": fps must be > 0");
  if (skeleton.num_joints() == 0) return Status::Error(prefix + ": the skeleton has no joints");
  SFSAT_RETURN_IF_ERROR(script.Check());

  SFSAT_ASSIGN_OR_RETURN(const KeyChannels channels, ResolveChannels(script, skeleton, prefix));
  const std::vector<ResolvedKey> keys = ResolveKeys(script, channels, fps);
  const size_t num_rot = channels.joints.size() + 1;
  const KeyVelocities velocities = ComputeKeyVelocities(keys, num_rot);

  std::vector<WorldAxesPose> frames(num_frames);
  size_t segment = 0;  // keys[segment] <= t < keys[segment + 1]
  for (int f = 0; f < num_frames; ++f) {
    const double t = static_cast<double>(f) / fps;
    std::vector<Eigen::Quaterniond> rot(num_rot);
    Eigen::Vector3d translation;
    InterpolateKeys(keys, velocities, t, &segment, &rot, &translation);
    WorldAxesPose& pose = frames[f];
    for (size_t c = 0; c < channels.joints.size(); ++c) {
      pose.joint_delta_in_world_axes[channels.joints[c]] = rot[c].normalized();
    }
    // Root rotation about the root joint composes after the root's own role rotation.
    pose.joint_delta_in_world_axes[0] =
        (rot[channels.root_rotation_channel()] * pose.joint_delta_in_world_axes[0]).normalized();
    pose.root_translation_m = translation;
  }
  return frames;
}

SkeletonPose PoseFromWorldAxesPose(const Skeleton& skeleton, const WorldAxesPose& pose) {
  return PoseFromRoleRotations(skeleton, pose.joint_delta_in_world_axes, pose.root_translation_m);
}

StatusOr<std::vector<SkeletonPose>> SampleKeyframeScript(const KeyframeScript& script,
                                                         const Skeleton& skeleton, int num_frames,
                                                         double fps) {
  SFSAT_ASSIGN_OR_RETURN(const std::vector<WorldAxesPose> world,
                         SampleKeyframeScriptInWorldAxes(script, skeleton, num_frames, fps));
  std::vector<SkeletonPose> poses;
  poses.reserve(world.size());
  for (const WorldAxesPose& p : world) poses.push_back(PoseFromWorldAxesPose(skeleton, p));
  return poses;
}

namespace {
nlohmann::json RotationToJson(const Eigen::Quaterniond& q) {
  const Eigen::AngleAxisd aa(q.normalized());
  nlohmann::json j;
  j["axis"] = {aa.axis().x(), aa.axis().y(), aa.axis().z()};
  j["angle_deg"] = RadToDeg(aa.angle());
  return j;
}
}  // namespace

nlohmann::json KeyframeScriptToJson(const KeyframeScript& script) {
  nlohmann::json j;
  j["name"] = script.name;
  if (!script.description.empty()) j["description"] = script.description;
  j["source"] = script.source_name;
  const bool seconds = script.time_unit == KeyTimeUnit::kSeconds;
  nlohmann::json keys = nlohmann::json::array();
  for (const Keyframe& k : script.keyframes) {
    nlohmann::json jk;
    jk[seconds ? "time_s" : "frame"] = k.time;
    if (k.hold > 0) jk[seconds ? "hold_s" : "hold_frames"] = k.hold;
    jk["ease"] = EaseName(k.ease);
    if (k.rest) jk["rest"] = true;
    for (const auto& [role, q] : k.role_rotations) jk["rotations"][role] = RotationToJson(q);
    for (const auto& [name, q] : k.joint_rotations) jk["joints"][name] = RotationToJson(q);
    if (k.root_translation_m) {
      jk["root_translation_m"] = {k.root_translation_m->x(), k.root_translation_m->y(),
                                  k.root_translation_m->z()};
    }
    if (k.root_rotation) jk["root_rotation"] = RotationToJson(*k.root_rotation);
    keys.push_back(jk);
  }
  j["keyframes"] = keys;
  return j;
}

}  // namespace sfsat
