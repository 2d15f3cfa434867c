// sfsat eval <what> ...: score an estimate against the sequence's ground truth.
// Subcommands register through apps/eval_subcommands.h; this file holds the
// `eval` command itself and its `hull` subcommand:
//
// sfsat eval hull SEQUENCE --frame N [-o DIR]: runs the SFS pipeline of
// `sfsat hull` (tracker/sfs/frame_hull.h; the same option keys and flags) on
// frame N, loads the reference surface of that frame
// (metrics/shape/reference_mesh.h) and scores hull IoU, Chamfer, the fraction of
// the surface inside the hull and CSP accuracy. Prints a table on stdout; with -o
// writes DIR/metrics.json and DIR/summary.json (the hull's counts and timings).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "apps/command_flags.h"
#include "apps/command_registry.h"
#include "apps/eval_subcommands.h"
#include "apps/pipeline/evaluate_hull.h"
#include "core/sequence/sequence.h"

namespace sfsat {

std::vector<CommandRegistration>& EvalSubcommandRegistry() {
  static std::vector<CommandRegistration> registry;
  return registry;
}

namespace {

// ------------------------------------------------------------- eval hull --

struct EvalHullCommandOptions {
  EvalHullOptions run;
  HullShorthandFlags flags;
};

void SetUpEvalHull(CLI::App& cmd, CommandAction* action) {
  auto command = std::make_shared<EvalHullCommandOptions>();
  EvalHullOptions* o = &command->run;
  cmd.add_option("sequence", o->sequence, "Sequence directory (with gt/)")->required();
  cmd.add_option("--frame", o->frame, "Frame index")->capture_default_str();
  cmd.add_option("-o,--output", o->output, "Write metrics.json and summary.json here");
  AddForceFlag(cmd, &o->force);
  AddOptionSourceFlags(cmd, &o->options, "sfs.hull.voxel_size_m=0.01");
  AddHullShorthandFlags(cmd, &command->flags);
  AddOptionsTableFlag(cmd, HullOptionsTable);
  cmd.add_option("--mesh", o->mesh,
                 "Reference mesh PLY posed at the frame (default: gt/meshes/<frame>.ply, else "
                 "gt/mesh_reference.ply posed by gt/part_motions.csv)");
  cmd.add_option("--mesh-spacing-mm", o->mesh_spacing_mm,
                 "Spacing of the reference surface samples (mm)")
      ->capture_default_str();
  cmd.add_option("--inside-tolerance-voxels", o->inside_tolerance_voxels,
                 "A surface point is inside the hull when an occupied voxel is within this "
                 "many voxels (L-inf)")
      ->capture_default_str();
  *action = [command]() -> Status {
    EvalHullOptions options = command->run;
    options.options.flags = HullShorthandKeys(command->flags);
    SFSAT_ASSIGN_OR_RETURN(const HullEvaluationRun run, RunHullEvaluation(options));
    std::cout << run.table;
    return Status::Ok();
  };
}

// ------------------------------------------------------------------ eval --

void SetUpEval(CLI::App& cmd, CommandAction* action) {
  cmd.require_subcommand(1);
  auto& registry = EvalSubcommandRegistry();
  std::sort(registry.begin(), registry.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  // Stable storage for the subcommands' actions (set now, run after parsing).
  auto subcommands = std::make_shared<std::vector<std::pair<CLI::App*, CommandAction>>>();
  subcommands->reserve(registry.size());
  for (const CommandRegistration& reg : registry) {
    CLI::App* sub = cmd.add_subcommand(reg.name, reg.description);
    subcommands->emplace_back(sub, CommandAction());
    reg.set_up(*sub, &subcommands->back().second);
  }
  *action = [subcommands]() -> Status {
    for (auto& [sub, sub_action] : *subcommands) {
      if (!sub->parsed()) continue;
      if (!sub_action) return Status::Error("eval " + sub->get_name() + ": nothing to run");
      return sub_action().WithContext(sub->get_name());
    }
    return Status::Error("no evaluation chosen (see sfsat eval --help)");
  };
}

}  // namespace
}  // namespace sfsat

SFSAT_REGISTER_EVAL_SUBCOMMAND(hull, "Score the visual hull and CSPs of one frame against gt/",
                               ::sfsat::SetUpEvalHull);
SFSAT_REGISTER_COMMAND(eval, "Score estimates against a sequence's ground truth (gt/)",
                       ::sfsat::SetUpEval);
