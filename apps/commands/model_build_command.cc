// sfsat model build SUBJECT_DIR -o MODEL: the articulated model from images only
// (tracker/model/subject_model.h): the body shape from SUBJECT_DIR/turntable,
// one joint from each exercise SUBJECT_DIR/calib_<joint>, registration, merge
// and cutting into parts. SUBJECT_DIR is what `sfsat render --suite default`
// writes. Writes a model (docs/model_format.md) with modeling/ beside it.
// Options are keys (`--options-table`), set with --config and --set.
#include "apps/commands/model_build_command.h"

#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "apps/command_flags.h"
#include "apps/pipeline/hull_run_options.h"
#include "apps/pipeline/option_sources.h"
#include "core/io/option_fields.h"
#include "core/sequence/sequence.h"
#include "tracker/model/subject_model_output.h"

#ifndef SFSAT_GIT_COMMIT
#define SFSAT_GIT_COMMIT "unknown"
#endif

namespace sfsat {
namespace {

namespace fs = std::filesystem;

struct ModelBuildOptions {
  std::string subject;
  std::string output;
  OptionSources sources;
  int threads = 2;
  bool ascii = false, quiet = false;
};

std::string OptionsTable() { return OptionsTableMarkdown(OptionRows(SubjectModelOptions())); }

// Every num_threads key of the stages.
nlohmann::json ThreadKeys(int threads) {
  nlohmann::json j = nlohmann::json::object();
  j["shape"]["alignment"]["rigid"]["num_threads"] = threads;
  SetSfsThreadKeys(threads, &j["shape"]["frames"]["sfs"]);
  j["shape"]["refinement"]["num_threads"] = threads;
  j["shape"]["surface"]["num_threads"] = threads;
  j["joint"]["num_threads"] = threads;
  j["joint"]["alignment"]["num_threads"] = threads;
  SetSfsThreadKeys(threads, &j["joint"]["frames"]["sfs"]);
  j["registration"]["body_alignment"]["num_threads"] = threads;
  j["registration"]["limb_alignment"]["num_threads"] = threads;
  return j;
}

// The sequences the build reads; a missing one is named with what to render.
Status CheckSubjectDir(const std::string& subject, const SubjectModelOptions& options) {
  std::vector<std::string> missing;
  std::vector<std::string> names = {"turntable"};
  for (const std::string& role : SubjectJointRoles(options)) {
    names.push_back(ExerciseSequenceName(role));
  }
  for (const std::string& name : names) {
    if (!fs::exists(fs::path(subject) / name / "sequence.json")) missing.push_back(name);
  }
  if (missing.empty()) return Status::Ok();
  std::string list;
  for (const std::string& m : missing) list += (list.empty() ? "" : ", ") + m;
  return Status::Error(subject + ": missing sequence(s) " + list +
                       " (a subject folder holds the turntable and the exercises of the "
                       "modeling protocol, as `sfsat render --suite default` writes them; "
                       "calib_waist when waist is on)");
}

Status RunModelBuild(const ModelBuildOptions& o) {
  if (o.threads < 1) {
    return Status::Error("--threads: expected >= 1, got " + std::to_string(o.threads));
  }
  OptionSources sources = o.sources;
  sources.flags = ThreadKeys(o.threads);
  SubjectModelOptions options;
  SFSAT_RETURN_IF_ERROR(
      ApplyOptionSources(sources, &options).WithContext("sfsat model build options"));
  SFSAT_RETURN_IF_ERROR(CheckSubjectDir(o.subject, options));
  const auto log = [&](const std::string& message) {
    if (!o.quiet) std::cerr << "model build: " << message << "\n";
  };
  SubjectModelInputs inputs;
  // Absolute, so that the model names its reference sequence from anywhere.
  inputs.turntable_sequence =
      fs::absolute(fs::path(o.subject) / "turntable").lexically_normal().string();
  log("reading " + inputs.turntable_sequence);
  {
    SFSAT_ASSIGN_OR_RETURN(const SequenceReader reader,
                           SequenceReader::Open(inputs.turntable_sequence));
    SFSAT_ASSIGN_OR_RETURN(inputs.turntable, ReadTurntableInput(reader, {}, o.threads));
  }
  inputs.read_exercise = [&](const std::string& role) -> StatusOr<TurntableInput> {
    const std::string dir = (fs::path(o.subject) / ExerciseSequenceName(role)).string();
    SFSAT_ASSIGN_OR_RETURN(const SequenceReader reader, SequenceReader::Open(dir));
    return ReadTurntableInput(reader, {}, o.threads);
  };
  StatusOr<SubjectModel> subject = BuildSubjectModel(inputs, options, log);
  if (!subject.ok()) return subject.status();
  for (const std::string& warning : subject->warnings) {
    std::cerr << "model build: warning: " << warning << "\n";
  }
  SubjectOutputInfo info;
  info.subject_dir = o.subject;
  info.binary_ply = !o.ascii;
  info.provenance = {{"generator", "sfsat model build"}, {"commit", SFSAT_GIT_COMMIT}};
  SFSAT_RETURN_IF_ERROR(WriteSubjectModel(o.output, *subject, options, info));
  std::ostringstream line;
  line.precision(3);
  line << "wrote " << o.output << ": " << subject->model.points.size() << " points, "
       << subject->model.NumDof() << " DOF; " << subject->total_time_s << " s (shape "
       << subject->shape_time_s << " s, joints " << subject->joints_time_s << " s)";
  log(line.str());
  return Status::Ok();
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
  *action = [o]() { return RunModelBuild(*o); };
}

}  // namespace sfsat
