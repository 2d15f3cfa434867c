// sfsat model shape TURNTABLE_SEQ -o DIR: the body shape by rigid SFS across
// time (tracker/model/turntable_shape.h): the turntable alignment with loop
// closure, the visual hull refined by every frame's silhouettes, its colored
// surface voxels. Writes the directory of docs/shape_format.md. The switches
// below are the paper's ablations (backward term, color term, loop closure,
// coarse search).
#include "apps/commands/model_shape_command.h"

#include <charconv>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "apps/command_flags.h"
#include "apps/pipeline/hull_run_options.h"
#include "apps/pipeline/option_sources.h"
#include "core/io/option_fields.h"
#include "core/io/output_folder.h"
#include "core/sequence/sequence.h"
#include "core/util/progress_bar.h"
#include "tracker/model/shape_output.h"
#include "tracker/model/turntable_shape.h"

#ifndef SFSAT_GIT_COMMIT
#define SFSAT_GIT_COMMIT "unknown"
#endif

namespace sfsat {
namespace {

const TurntableShapeOptions& Defaults() {
  static const TurntableShapeOptions defaults;
  return defaults;
}

// The shorthand flags, each a name for keys of TurntableShapeOptions (unset:
// the key keeps its value from the defaults or --config).
struct ModelShapeFlags {
  std::optional<double> voxel_mm;  // refinement.voxel_size_m, in mm
  std::optional<std::string> carving;
  std::optional<double> margin_px;
  std::optional<int> max_missed_views;
  std::optional<int> tolerant_missed_views;
  bool no_backward = false, no_color = false, no_loop_closure = false, no_neighbour_edges = false;
  bool no_coarse_search = false, no_constant_velocity = false;
  std::optional<double> tau;
  std::optional<int> max_points;
  int threads = 2;  // every num_threads
};

struct ModelShapeOptions {
  std::string sequence;
  std::string output;
  std::string frames;
  OptionSources sources;
  ModelShapeFlags flags;
  bool ascii = false, quiet = false;
  bool force = false;
};

nlohmann::json ShorthandKeys(const ModelShapeFlags& f) {
  nlohmann::json j = nlohmann::json::object();
  if (f.voxel_mm) j["refinement"]["voxel_size_m"] = *f.voxel_mm * 1e-3;
  if (f.carving) j["refinement"]["carving"] = *f.carving == "centre" ? "voxel_centre" : *f.carving;
  if (f.margin_px) j["refinement"]["conservative_margin_px"] = *f.margin_px;
  if (f.max_missed_views) j["refinement"]["max_missed_views"] = *f.max_missed_views;
  if (f.tolerant_missed_views) j["tolerant_max_missed_views"] = *f.tolerant_missed_views;
  nlohmann::json& alignment = j["alignment"];
  if (f.no_backward) alignment["rigid"]["use_backward"] = false;
  if (f.no_color) alignment["rigid"]["use_color"] = false;
  if (f.tau) alignment["rigid"]["tau"] = *f.tau;
  if (f.no_loop_closure) alignment["loop_closure"]["enabled"] = false;
  if (f.no_neighbour_edges) alignment["loop_closure"]["neighbour_edges"] = false;
  if (f.no_coarse_search) alignment["coarse_search"]["enabled"] = false;
  if (f.no_constant_velocity) alignment["constant_velocity"] = false;
  if (f.max_points) j["frames"]["max_points"] = *f.max_points;
  alignment["rigid"]["num_threads"] = f.threads;
  SetSfsThreadKeys(f.threads, &j["frames"]["sfs"]);
  j["refinement"]["num_threads"] = f.threads;
  j["surface"]["num_threads"] = f.threads;
  return j;
}

std::string ModelShapeOptionsTable() { return OptionsTableMarkdown(OptionRows(Defaults())); }

bool ParseIndex(const std::string& text, int* value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, *value);
  return ec == std::errc() && ptr == end && *value >= 0;
}

// --frames: FIRST:LAST[:STEP] (inclusive) or a list N,N,... (empty: every frame).
Status ParseFrames(const std::string& text, int num_frames, std::vector<int>* frames) {
  frames->clear();
  if (text.empty()) return Status::Ok();
  const std::string expected =
      "--frames " + text + ": expected FIRST:LAST, FIRST:LAST:STEP or N,N,...";
  if (text.find(':') != std::string::npos) {
    std::vector<std::string> parts;
    std::stringstream ss(text);
    std::string part;
    while (std::getline(ss, part, ':')) parts.push_back(part);
    int first = 0, last = 0, step = 1;
    if (parts.size() < 2 || parts.size() > 3 || !ParseIndex(parts[0], &first) ||
        !ParseIndex(parts[1], &last) || (parts.size() == 3 && !ParseIndex(parts[2], &step)) ||
        step < 1 || last < first) {
      return Status::Error(expected);
    }
    for (int f = first; f <= last; f += step) frames->push_back(f);
  } else {
    std::stringstream ss(text);
    std::string item;
    while (std::getline(ss, item, ',')) {
      int f = 0;
      if (!ParseIndex(item, &f)) return Status::Error(expected);
      frames->push_back(f);
    }
  }
  for (int f : *frames) {
    if (f >= num_frames) {
      return Status::Error("--frames " + text + ": frame " + std::to_string(f) +
                           " is out of range (the sequence has " + std::to_string(num_frames) +
                           " frames)");
    }
  }
  return Status::Ok();
}

StatusOr<TurntableShapeOptions> ToShapeOptions(const ModelShapeOptions& o) {
  if (o.flags.voxel_mm && !(*o.flags.voxel_mm > 0)) {
    return Status::Error("--voxel-mm: expected a voxel size > 0, got " +
                         std::to_string(*o.flags.voxel_mm));
  }
  if (o.flags.threads < 1) {
    return Status::Error("--threads: expected >= 1, got " + std::to_string(o.flags.threads));
  }
  OptionSources sources = o.sources;
  sources.flags = ShorthandKeys(o.flags);
  TurntableShapeOptions options;
  SFSAT_RETURN_IF_ERROR(
      ApplyOptionSources(sources, &options).WithContext("sfsat model shape options"));
  return options;
}

Status RunModelShape(const ModelShapeOptions& o) {
  SFSAT_ASSIGN_OR_RETURN(const TurntableShapeOptions options, ToShapeOptions(o));
  const OutputFolderOptions folder_options{
      .kind = "shape", .inputs = {o.sequence, o.sources.config_file}, .force = o.force};
  SFSAT_RETURN_IF_ERROR(CheckOutputTarget(o.output, folder_options));
  SFSAT_ASSIGN_OR_RETURN(const SequenceReader reader, SequenceReader::Open(o.sequence));
  std::vector<int> frames;
  SFSAT_RETURN_IF_ERROR(ParseFrames(o.frames, reader.info().num_frames, &frames));
  const auto log = [&](const std::string& message) {
    if (!o.quiet) std::cerr << "model shape: " << message << "\n";
  };
  log("reading " + o.sequence);
  SFSAT_ASSIGN_OR_RETURN(const TurntableInput input,
                         ReadTurntableInput(reader, frames, o.flags.threads));
  log(std::to_string(input.frames.size()) + " frames x " + std::to_string(input.rig().size()) +
      " cameras, refined hull at " +
      std::to_string(options.refinement.voxel_size_m * 1e3).substr(0, 4) + " mm");
  ProgressBar bar("model shape: aligned", static_cast<int>(input.frames.size()), "frames",
                  !o.quiet);
  ShapeProgress progress;
  progress.stage = log;
  progress.frames = [&](int done, int total) {
    bar.Set(done);
    if (done == total) bar.Finish();
  };
  StatusOr<TurntableShape> shape = BuildTurntableShape(input, options, progress);
  bar.Finish();
  if (!shape.ok()) return shape.status();
  const TurntableAlignment& a = shape->alignment;
  const LoopClosureReport& loop = a.loop_closure;
  std::ostringstream line;
  line.precision(3);
  line << "aligned in " << a.total_time_s << " s";
  if (loop.applied) {
    line << "; loop closure error " << loop.loop_rotation_deg_before << " deg / "
         << loop.loop_translation_mm_before << " mm, spread over " << loop.num_edges
         << " edges: at most " << loop.max_edge_rotation_deg_after << " deg / "
         << loop.max_edge_translation_mm_after << " mm each";
  }
  log(line.str());
  log("refined hull: " + std::to_string(shape->hull.num_occupied_voxels) + " voxels (" +
      std::to_string(shape->hull.num_surface_voxels) + " on the surface) from " +
      std::to_string(shape->hull.num_views) + " views; total " +
      std::to_string(shape->total_time_s).substr(0, 5) + " s");
  for (const std::string& warning : shape->warnings) {
    std::cerr << "model shape: warning: " << warning << "\n";
  }
  ShapeOutputOptions output;
  output.binary_ply = !o.ascii;
  output.sequence = o.sequence;
  output.provenance = {{"generator", "sfsat model shape"}, {"commit", SFSAT_GIT_COMMIT}};
  SFSAT_ASSIGN_OR_RETURN(OutputFolder folder, OutputFolder::Prepare(o.output, folder_options));
  SFSAT_RETURN_IF_ERROR(WriteTurntableShape(folder.path(), *shape, options, output));
  SFSAT_RETURN_IF_ERROR(folder.Commit());
  log("wrote " + o.output);
  return Status::Ok();
}

}  // namespace

void SetUpModelShape(CLI::App& cmd, CommandAction* action) {
  auto o = std::make_shared<ModelShapeOptions>();
  cmd.add_option("sequence", o->sequence, "Turntable sequence directory")->required();
  cmd.add_option("-o,--output", o->output, "Output directory (docs/shape_format.md)")->required();
  cmd.add_option("--frames", o->frames,
                 "Frames to use: FIRST:LAST[:STEP] or N,N,... (default: all; the first is the "
                 "reference)");
  AddOptionSourceFlags(cmd, &o->sources, "alignment.rigid.tau=0.01");
  AddOptionsTableFlag(cmd, ModelShapeOptionsTable);
  ModelShapeFlags& f = o->flags;
  const TurntableShapeOptions& d = Defaults();
  const auto with_default = [](const std::string& help, const auto& value) {
    std::ostringstream text;
    text << help << " [default: " << value << "]";
    return text.str();
  };
  cmd.add_option("--voxel-mm", f.voxel_mm,
                 with_default("Voxel size of the refined hull, mm (= --set "
                              "refinement.voxel_size_m=X/1000)",
                              d.refinement.voxel_size_m * 1e3));
  cmd.add_option("--carving", f.carving,
                 with_default("Refined hull: conservative (voxel footprints) or centre (voxel "
                              "centres) (= --set refinement.carving=conservative|voxel_centre)",
                              EnumName(d.refinement.carving)))
      ->check(CLI::IsMember({"conservative", "centre"}));
  cmd.add_option("--margin-px", f.margin_px,
                 with_default("Conservative carving: pixels added to each voxel footprint; 0.5 "
                              "contains the subject, about one voxel fatter (= --set "
                              "refinement.conservative_margin_px=X)",
                              d.refinement.conservative_margin_px));
  cmd.add_option("--max-missed-views", f.max_missed_views,
                 with_default("Refined hull: keep a voxel missed by at most this many of the K x "
                              "J silhouettes, 0 strict (= --set refinement.max_missed_views=N)",
                              d.refinement.max_missed_views))
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--tolerant-missed-views", f.tolerant_missed_views,
                 with_default("Also carve hull_tolerant.ply with this many missed views, 0 none "
                              "(= --set tolerant_max_missed_views=N)",
                              d.tolerant_max_missed_views))
      ->check(CLI::NonNegativeNumber);
  cmd.add_flag("--no-backward", f.no_backward,
               "Alignment without the backward term (= --set alignment.rigid.use_backward=false)");
  cmd.add_flag("--no-color", f.no_color,
               "Alignment with silhouettes only (= --set alignment.rigid.use_color=false)");
  cmd.add_flag("--no-loop-closure", f.no_loop_closure,
               "Keep the direct alignments to the reference, the paper (= --set "
               "alignment.loop_closure.enabled=false)");
  cmd.add_flag("--no-neighbour-edges", f.no_neighbour_edges,
               "Loop closure with the reference edges and the loop edge only (= --set "
               "alignment.loop_closure.neighbour_edges=false)");
  cmd.add_flag("--no-coarse-search", f.no_coarse_search,
               "Start the first alignment from the identity (= --set "
               "alignment.coarse_search.enabled=false)");
  cmd.add_flag("--no-constant-velocity", f.no_constant_velocity,
               "Start each frame from the previous estimate (= --set "
               "alignment.constant_velocity=false)");
  cmd.add_option("--tau", f.tau,
                 with_default("Weight of the squared silhouette distance against color (= --set "
                              "alignment.rigid.tau=X)",
                              d.alignment.alignment.tau));
  cmd.add_option("--max-points", f.max_points,
                 with_default("CSPs per frame used by the alignment, 0 all (= --set "
                              "frames.max_points=N)",
                              d.frames.max_points));
  cmd.add_option("--threads", f.threads,
                 "Worker threads of reading and of every stage (= --set <stage>.num_threads=N)")
      ->capture_default_str();
  cmd.add_flag("--ascii", o->ascii, "Write ASCII PLY instead of binary");
  cmd.add_flag("-q,--quiet", o->quiet, "No progress output");
  AddForceFlag(cmd, &o->force);
  *action = [o]() { return RunModelShape(*o); };
}

}  // namespace sfsat
