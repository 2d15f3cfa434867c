// Scenarios and suites: the YAML files that say what to render (docs/scenarios.md).
//
// A scenario names an avatar, a camera rig, a motion (keyframe script, BVH clip with
// retargeting, or a modeling-protocol generator), a frame count and rate, a noise
// profile and a seed. A suite lists the scenarios of a subject (modeling protocol +
// motions to track) and the runs to perform on them. The formats are documented in
// docs/scenarios.md; the shipped library is scenarios/library/.
//
// Paths inside a scenario (avatar .glb, role map, motion script, BVH, retarget map) are
// relative to the scenario file; ReadScenario makes them absolute. Two tokens are
// expanded first: ${SHARED_DATA} (the third-party data folder: $SFSAT_SHARED_DATA_DIR
// if set, else <source>/testdata) and ${SFSAT_SOURCE} (the source tree).
// Conventions: metres, seconds, degrees only in the YAML keys ending in _deg.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/camera/rig.h"
#include "core/skeleton/skeleton.h"
#include "core/util/status.h"
#include "scenarios/motion/keyframe_script.h"
#include "scenarios/protocol/modeling_protocol.h"

namespace sfsat {

struct AvatarSpec {
  // "builtin:default", "builtin:plain" (uniform colors), or a .glb/.gltf path
  // (absolute after ReadScenario).
  std::string source = "builtin:default";
  // Role map YAML for a glTF avatar (renderer/avatar/avatar.h); "" for builtins.
  std::string role_map;
  // Parameters of the procedural avatar (height_m, shoulder_width_m, ...), passed
  // through to the renderer, which validates the names.
  std::map<std::string, double> params;
};

struct MotionSpec {
  std::string type;             // "keyframes" | "bvh" | "protocol"
  std::string path;             // keyframe script or BVH file (absolute after reading)
  std::string retarget_map;     // BVH: joint map YAML (absolute after reading)
  int bvh_first_frame = 0;      // BVH: first source frame used
  ProtocolMotionSpec protocol;  // protocol: the generator (num_frames set from the scenario)
  // keyframes: the script, read from `path` or given inline under `script:`.
  KeyframeScript inline_script;
};

// Upper bound on a scenario's num_frames (and the --frames override): an hour at
// 30 fps. The rig's cameras are bounded by kMaxRigCameras (core/camera/rig.h).
inline constexpr int kMaxScenarioFrames = 108000;

struct ScenarioSpec {
  std::string name;
  std::string description;
  AvatarSpec avatar;
  RingRigOptions rig;
  MotionSpec motion;
  int num_frames = 0;
  double fps = 30.0;
  std::string noise_profile = "clean";  // "clean" | "realistic" | "harsh"
  uint64_t seed = 1;
  // Renderer lighting parameters, passed through (names validated by the renderer).
  std::map<std::string, double> lighting;
  std::string source_path;  // the scenario file (absolute)
};

// The noise profiles a scenario may name.
const std::vector<std::string>& NoiseProfiles();

// Reads and validates a scenario; errors name the file and the key. For keyframe
// motions the script is read too (so its errors surface here).
StatusOr<ScenarioSpec> ReadScenario(const std::string& path);
// Same from a parsed document; relative paths resolve against base_dir.
StatusOr<ScenarioSpec> ParseScenario(const YAML::Node& node, const std::string& source_name,
                                     const std::string& base_dir);

// Command-line style overrides for quick runs (`--frames`, `--cameras`, `--size`).
struct ScenarioOverrides {
  std::optional<int> num_frames;
  std::optional<int> num_cameras;
  std::optional<int> width;   // pixels; with height
  std::optional<int> height;  // pixels
  std::optional<double> fps;
  std::optional<std::string> noise_profile;
  std::optional<uint64_t> seed;

  bool empty() const;
};
// Parses "WIDTHxHEIGHT" ("320x240").
Status ParseImageSize(const std::string& text, int* width, int* height);
// Applies the overrides; the focal length follows the image size (the rig keeps its
// horizontal field of view). Fails naming the override that is out of range.
Status ApplyOverrides(const ScenarioOverrides& overrides, ScenarioSpec* spec);

// The effective configuration, written beside the outputs (sequence.json provenance).
nlohmann::json ScenarioToJson(const ScenarioSpec& spec);

// Per-frame poses of the scenario's motion on the avatar's skeleton (which must
// carry canonical roles): spec.num_frames poses at spec.fps. For a BVH motion,
// `import_report` (when given) receives what the import did
// (RetargetSummaryToJson, scenarios/bvh/retarget.h) and `import_text` its
// description for people; both stay empty for other motions.
StatusOr<std::vector<SkeletonPose>> GenerateMotion(const ScenarioSpec& spec,
                                                   const Skeleton& avatar_skeleton,
                                                   nlohmann::json* import_report = nullptr,
                                                   std::string* import_text = nullptr);

// Suites: a subject's modeling protocol and motions, and what to run on them.
struct SuiteSpec {
  std::string name;
  std::string description;
  std::vector<std::string> modeling;        // resolved scenario paths (protocol sequences)
  std::vector<std::string> motions;         // resolved scenario paths (motions to track)
  std::vector<std::string> scenario_paths;  // modeling then motions
  // Steps to perform, in order, from: render, model, track, evaluate, report.
  std::vector<std::string> runs = {"render", "model", "track", "evaluate", "report"};
  // Named ablations: option key -> value (strings, interpreted by the runner).
  std::map<std::string, std::map<std::string, std::string>> ablations;
  ScenarioOverrides overrides;  // applied to every scenario of the suite
  std::string source_path;
};
const std::vector<std::string>& SuiteRunSteps();

// Reads a suite; scenario entries are library names ("kick") or paths relative to the
// suite file; every one must resolve to an existing file.
StatusOr<SuiteSpec> ReadSuite(const std::string& path);
nlohmann::json SuiteToJson(const SuiteSpec& suite);

// <source>/scenarios/library.
std::string ScenarioLibraryDir();
// The third-party data folder: $SFSAT_SHARED_DATA_DIR if set, else <source>/testdata.
std::string SharedDataDir();
// An existing path as given, else library/<name>.yaml or library/<name> ("kick",
// "ci/kick_small"); fails listing where it looked.
StatusOr<std::string> ResolveScenario(const std::string& name_or_path);
// Same for suites: "default" -> library/default_suite.yaml.
StatusOr<std::string> ResolveSuite(const std::string& name_or_path);
// Expands ${SHARED_DATA} and ${SFSAT_SOURCE}, then makes a relative path absolute
// against base_dir.
std::string ResolveScenarioPath(const std::string& path, const std::string& base_dir);

}  // namespace sfsat
