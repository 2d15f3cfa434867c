#include "apps/pipeline/render_scenario.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

#include "apps/pipeline/subject.h"
#include "core/io/contained_path.h"
#include "core/io/json_fields.h"
#include "core/io/output_folder.h"
#include "core/io/text_file.h"
#include "renderer/gl/gl_context.h"
#include "scenarios/scenario/scenario.h"

namespace sfsat {
namespace fs = std::filesystem;

#ifndef SFSAT_GIT_COMMIT
#define SFSAT_GIT_COMMIT "unknown"
#endif

namespace {

Status WriteJson(const fs::path& path, const nlohmann::json& json) {
  return WriteTextFile(path.string(), JsonText(json) + "\n");
}

Status ToScenarioOverrides(const RenderOverrides& o, ScenarioOverrides* s) {
  s->num_frames = o.frames;
  s->num_cameras = o.cameras;
  s->noise_profile = o.noise;
  s->seed = o.seed;
  if (!o.size.empty()) {
    int w = 0, h = 0;
    SFSAT_RETURN_IF_ERROR(ParseImageSize(o.size, &w, &h).WithContext("--size"));
    s->width = w;
    s->height = h;
  }
  return Status::Ok();
}

Status ApplyLighting(const std::map<std::string, double>& lighting, LightingOptions* options) {
  for (const auto& [key, value] : lighting) {
    if (key == "ambient") {
      options->ambient = static_cast<float>(value);
    } else if (key == "intensity_scale") {
      for (auto& light : options->lights) light.intensity *= static_cast<float>(value);
    } else {
      return Status::Error("lighting." + key + ": unknown key (expected ambient, intensity_scale)");
    }
  }
  return options->Check().WithContext("lighting");
}

// The files a scenario reads, which its output may neither hold nor lie in.
std::vector<std::string> ScenarioInputs(const ScenarioSpec& spec) {
  std::vector<std::string> inputs = {spec.source_path, spec.motion.path, spec.motion.retarget_map,
                                     spec.avatar.role_map};
  if (spec.avatar.source.rfind("builtin:", 0) != 0) inputs.push_back(spec.avatar.source);
  return inputs;
}

// Renders spec into out_dir (a fresh folder) and marks it a complete sequence
// output; messages name shown_dir, where the folder ends up.
StatusOr<RenderedSequence> RenderSpec(const ScenarioSpec& spec, const std::string& out_dir,
                                      const std::string& shown_dir, const RenderOverrides& o) {
  SFSAT_ASSIGN_OR_RETURN(Avatar avatar, BuildAvatar(spec.avatar));
  nlohmann::json import_report;
  std::string import_text;
  SFSAT_ASSIGN_OR_RETURN(std::vector<SkeletonPose> poses,
                         GenerateMotion(spec, avatar.skeleton, &import_report, &import_text));
  if (!o.quiet && !import_text.empty()) std::cerr << spec.name << ": " << import_text;
  const CameraRig rig = MakeRingRig(spec.rig);

  SequenceRenderOptions options;
  SFSAT_ASSIGN_OR_RETURN(options.render.backend, ParseGlBackend(o.backend));
  options.render.color_samples = o.msaa;
  SFSAT_RETURN_IF_ERROR(
      ApplyLighting(spec.lighting, &options.render.lighting).WithContext(spec.source_path));
  options.noise_profile = spec.noise_profile;
  options.seed = spec.seed;
  options.contact_sheet_frame = o.contact_sheet_frame;
  options.posed_mesh_every = o.posed_mesh_every;
  options.show_progress = !o.quiet;

  SequenceInfo info;
  info.fps = spec.fps;
  info.scenario = spec.name;
  nlohmann::json config = ScenarioToJson(spec);
  config["render"] = {{"backend", o.backend},
                      {"msaa", o.msaa},
                      {"posed_mesh_every", o.posed_mesh_every},
                      {"contact_sheet_frame", o.contact_sheet_frame}};
  info.provenance = {{"generator", "sfsat render"},
                     {"commit", SFSAT_GIT_COMMIT},
                     {"avatar", avatar.name},
                     {"avatar_vertices", avatar.mesh.num_vertices()},
                     {"avatar_triangles", avatar.mesh.num_triangles()},
                     {"config", config}};
  if (!import_report.is_null()) info.provenance["motion_import"] = import_report;

  SFSAT_ASSIGN_OR_RETURN(
      SequenceRenderSummary summary,
      RenderSequence(avatar, rig, poses, SkeletonPose::Rest(avatar.skeleton.num_joints()), info,
                     out_dir, options));
  const int camera_frames = summary.num_frames * summary.num_cameras;
  if (summary.num_empty_masks == camera_frames) {
    return Status::Error(
        spec.name + ": every rendered silhouette is empty (" + std::to_string(camera_frames) +
        " camera-frames): the subject is in no camera's view; check the avatar's size and "
        "placement (e.g. the glTF positions and unit_scale_m) and the rig's aim "
        "(target_in_world)");
  }
  if (summary.num_empty_masks > 0) {
    std::cerr << "render " << spec.name << ": warning: " << summary.num_empty_masks << " of "
              << camera_frames
              << " camera-frames have an empty silhouette (the subject is out of view)\n";
  }
  config["render"]["num_empty_masks"] = summary.num_empty_masks;
  config["timing"] = {{"total_s", summary.total_seconds},
                      {"render_s", summary.render_seconds},
                      {"skin_s", summary.skin_seconds},
                      {"render_camera_frames_per_s", summary.render_camera_frames_per_s},
                      {"total_camera_frames_per_s", summary.total_camera_frames_per_s}};
  SFSAT_RETURN_IF_ERROR(WriteJson(fs::path(out_dir) / "config.json", config));
  SFSAT_RETURN_IF_ERROR(WriteOutputMarker(out_dir, "sequence"));
  if (!o.quiet) {
    std::cerr << "rendered " << spec.name << ": " << summary.num_frames << " frames x "
              << summary.num_cameras << " cameras in " << summary.total_seconds << " s ("
              << summary.render_camera_frames_per_s << " camera-frames/s rendering, "
              << summary.total_camera_frames_per_s << " overall) -> " << shown_dir << "\n";
  }
  return RenderedSequence{spec.name, shown_dir, summary};
}

}  // namespace

StatusOr<RenderedSequence> RenderScenarioByName(const std::string& name_or_path,
                                                const std::string& out_dir,
                                                const RenderOverrides& o) {
  SFSAT_ASSIGN_OR_RETURN(const std::string path, ResolveScenario(name_or_path));
  SFSAT_ASSIGN_OR_RETURN(ScenarioSpec spec, ReadScenario(path));
  ScenarioOverrides overrides;
  SFSAT_RETURN_IF_ERROR(ToScenarioOverrides(o, &overrides));
  SFSAT_RETURN_IF_ERROR(ApplyOverrides(overrides, &spec));
  SFSAT_ASSIGN_OR_RETURN(
      OutputFolder folder,
      OutputFolder::Prepare(
          out_dir, {.kind = "sequence", .inputs = ScenarioInputs(spec), .force = o.force}));
  SFSAT_ASSIGN_OR_RETURN(RenderedSequence rendered, RenderSpec(spec, folder.path(), out_dir, o));
  SFSAT_RETURN_IF_ERROR(folder.Commit());
  return rendered;
}

StatusOr<std::vector<RenderedSequence>> RenderSuite(const std::string& name_or_path,
                                                    const std::string& out_dir,
                                                    const RenderOverrides& o) {
  SFSAT_ASSIGN_OR_RETURN(const std::string path, ResolveSuite(name_or_path));
  SFSAT_ASSIGN_OR_RETURN(const SuiteSpec suite, ReadSuite(path));
  ScenarioOverrides overrides;
  SFSAT_RETURN_IF_ERROR(ToScenarioOverrides(o, &overrides));
  // Every scenario is read and its name checked before anything is rendered: the
  // name becomes a folder inside out_dir.
  std::vector<ScenarioSpec> specs;
  std::set<std::string> names;
  std::vector<std::string> inputs = {path};
  for (const std::string& scenario_path : suite.scenario_paths) {
    SFSAT_ASSIGN_OR_RETURN(ScenarioSpec spec, ReadScenario(scenario_path));
    SFSAT_RETURN_IF_ERROR(ApplyOverrides(suite.overrides, &spec).WithContext(suite.source_path));
    SFSAT_RETURN_IF_ERROR(ApplyOverrides(overrides, &spec));
    SFSAT_RETURN_IF_ERROR(CheckPathComponent(spec.name, "field 'name': scenario name")
                              .WithContext(scenario_path)
                              .WithContext(suite.source_path));
    if (!names.insert(spec.name).second) {
      return Status::Error(suite.source_path + ": two scenarios are named '" + spec.name +
                           "' (the second in " + scenario_path +
                           "); each renders into OUTPUT/<name>, so names must be unique");
    }
    for (const std::string& input : ScenarioInputs(spec)) inputs.push_back(input);
    specs.push_back(std::move(spec));
  }
  SFSAT_ASSIGN_OR_RETURN(
      OutputFolder folder,
      OutputFolder::Prepare(out_dir, {.kind = "suite", .inputs = inputs, .force = o.force}));
  std::vector<RenderedSequence> out;
  for (size_t index = 0; index < specs.size(); ++index) {
    const ScenarioSpec& spec = specs[index];
    if (!o.quiet) {
      std::cerr << "suite " << suite.name << ": [" << index + 1 << "/" << specs.size() << "] "
                << spec.name << "\n";
    }
    SFSAT_ASSIGN_OR_RETURN(RenderedSequence seq,
                           RenderSpec(spec, (fs::path(folder.path()) / spec.name).string(),
                                      (fs::path(out_dir) / spec.name).string(), o));
    out.push_back(std::move(seq));
  }
  nlohmann::json suite_json = SuiteToJson(suite);
  SFSAT_RETURN_IF_ERROR(WriteJson(fs::path(folder.path()) / "suite.json", suite_json));
  SFSAT_RETURN_IF_ERROR(folder.Commit());
  return out;
}

}  // namespace sfsat
