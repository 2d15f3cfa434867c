// sfsat hull SEQUENCE --frame N -o DIR: the visual hull, bounding edges and
// colored surface points of one frame (apps/pipeline/hull_frame.h). The SFS
// options are the `sfs.*` keys of `sfsat track`, set with --config and --set; the
// shorthand flags name keys (their help says which).
#include <memory>

#include "apps/command_flags.h"
#include "apps/command_registry.h"
#include "apps/pipeline/hull_frame.h"
#include "apps/pipeline/hull_run_options.h"

namespace sfsat {
namespace {

struct HullCommandOptions {
  HullFrameRunOptions run;
  HullShorthandFlags flags;
};

void SetUp(CLI::App& cmd, CommandAction* action) {
  auto o = std::make_shared<HullCommandOptions>();
  cmd.add_option("sequence", o->run.sequence, "Sequence directory")->required();
  cmd.add_option("-o,--output", o->run.output, "Output directory")->required();
  cmd.add_option("--frame", o->run.frame, "Frame index")->capture_default_str();
  AddOptionSourceFlags(cmd, &o->run.options, "sfs.hull.voxel_size_m=0.01");
  AddHullShorthandFlags(cmd, &o->flags);
  AddOptionsTableFlag(cmd, HullOptionsTable);
  cmd.add_flag("--ascii", o->run.ascii, "Write ASCII PLY instead of binary");
  AddForceFlag(cmd, &o->run.force);
  *action = [o]() {
    HullFrameRunOptions run = o->run;
    run.options.flags = HullShorthandKeys(o->flags);
    return RunHullFrame(run);
  };
}

}  // namespace
}  // namespace sfsat

SFSAT_REGISTER_COMMAND(hull, "Visual hull, bounding edges and CSPs of one frame", sfsat::SetUp);
