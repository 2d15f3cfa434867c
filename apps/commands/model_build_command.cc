// sfsat model build SUBJECT_DIR -o MODEL: the articulated model from images only
// (tracker/model/subject_model.h): the body shape from SUBJECT_DIR/turntable,
// one joint from each exercise SUBJECT_DIR/calib_<joint>, registration, merge
// and cutting into parts. SUBJECT_DIR is what `sfsat render --suite default`
// writes. Writes a model (docs/model_format.md) with modeling/ beside it.
// Options are keys (`--options-table`), set with --config and --set.
#include "apps/commands/model_build_command.h"

#include <memory>

#include "apps/command_flags.h"
#include "apps/pipeline/option_sources.h"
#include "apps/pipeline/subject_model_run.h"
#include "core/io/option_fields.h"

namespace sfsat {
namespace {

struct ModelBuildOptions {
  std::string subject;
  std::string output;
  OptionSources sources;
  int threads = 2;
  bool ascii = false, quiet = false, force = false;
};

std::string OptionsTable() { return OptionsTableMarkdown(OptionRows(SubjectModelOptions())); }

Status RunModelBuild(const ModelBuildOptions& o) {
  if (o.threads < 1) {
    return Status::Error("--threads: expected >= 1, got " + std::to_string(o.threads));
  }
  OptionSources sources = o.sources;
  sources.flags = SubjectModelThreadKeys(o.threads);
  SubjectBuildRun run;
  SFSAT_RETURN_IF_ERROR(
      ApplyOptionSources(sources, &run.options).WithContext("sfsat model build options"));
  run.subject = o.subject;
  run.output = o.output;
  if (!o.sources.config_file.empty()) run.extra_inputs.push_back(o.sources.config_file);
  run.threads = o.threads;
  run.binary_ply = !o.ascii;
  run.quiet = o.quiet;
  run.force = o.force;
  return RunSubjectBuild(run).status();
}

}  // namespace

void SetUpModelBuild(CLI::App& cmd, CommandAction* action) {
  auto o = std::make_shared<ModelBuildOptions>();
  cmd.add_option("subject", o->subject,
                 "Subject folder: the turntable and calib_<joint> sequences (what `sfsat render "
                 "--suite default` writes)")
      ->required();
  cmd.add_option("-o,--output", o->output, "Model directory to write (docs/model_format.md)")
      ->required();
  AddOptionSourceFlags(cmd, &o->sources, "cutting.leg_plane_deg=40");
  AddOptionsTableFlag(cmd, OptionsTable);
  cmd.add_option("--threads", o->threads, "Worker threads of reading and every stage")
      ->capture_default_str();
  cmd.add_flag("--ascii", o->ascii, "Write ASCII PLY instead of binary");
  cmd.add_flag("-q,--quiet", o->quiet, "No progress output");
  AddForceFlag(cmd, &o->force);
  *action = [o]() { return RunModelBuild(*o); };
}

}  // namespace sfsat
