// sfsat eval collisions MODEL SEQUENCE: the tracker's collision test at the
// sequence's true poses (apps/pipeline/true_pose_collisions.h). A flagged frame is
// a true pose the local-minima remedy would fight; the count should be 0.
#include <iostream>
#include <memory>

#include "apps/command_flags.h"
#include "apps/eval_subcommands.h"
#include "apps/pipeline/frame_selection.h"
#include "apps/pipeline/true_pose_collisions.h"
#include "core/io/option_fields.h"

namespace sfsat {
namespace {

struct EvalCollisionsOptions {
  std::string model_dir;
  std::string sequence;
  std::string frames;
  OptionSources options;
};

Status RunEvalCollisions(const EvalCollisionsOptions& o) {
  TrackerOptions options;
  SFSAT_RETURN_IF_ERROR(ApplyOptionSources(o.options, &options).WithContext("tracker options"));
  int first = 0, last = -1;
  if (!o.frames.empty()) SFSAT_RETURN_IF_ERROR(ParseFrameRange(o.frames, &first, &last));
  SFSAT_ASSIGN_OR_RETURN(const TruePoseCollisions result,
                         FindTruePoseCollisions(o.model_dir, o.sequence, first, last, options));
  for (const TruePoseCollisionFrame& f : result.flagged) {
    std::cout << "frame " << f.frame << ":";
    for (const std::string& c : f.collisions) std::cout << " " << c;
    std::cout << "\n";
  }
  std::cout << "true poses flagged as colliding: " << result.flagged.size() << " of "
            << result.num_frames << " frames\n";
  return Status::Ok();
}

void SetUpEvalCollisions(CLI::App& cmd, CommandAction* action) {
  auto o = std::make_shared<EvalCollisionsOptions>();
  cmd.add_option("model", o->model_dir, "Model directory (sfsat model oracle or build)")
      ->required();
  cmd.add_option("sequence", o->sequence, "Sequence directory with gt/")->required();
  cmd.add_option("--frames", o->frames, "Frames: FIRST:LAST (inclusive), FIRST: or N");
  AddOptionSourceFlags(cmd, &o->options, "remedy.collisions.min_fraction=0.3");
  *action = [o]() { return RunEvalCollisions(*o); };
}

}  // namespace
}  // namespace sfsat

SFSAT_REGISTER_EVAL_SUBCOMMAND(collisions,
                               "The tracker's collision test at a sequence's true poses: the "
                               "frames the local-minima remedy would wrongly fight",
                               ::sfsat::SetUpEvalCollisions);
