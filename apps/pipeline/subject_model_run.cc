#include "apps/pipeline/subject_model_run.h"

#include <filesystem>
#include <iostream>
#include <sstream>

#include "apps/pipeline/hull_run_options.h"
#include "core/io/output_folder.h"
#include "core/sequence/sequence.h"
#include "tracker/model/subject_model_output.h"

#ifndef SFSAT_GIT_COMMIT
#define SFSAT_GIT_COMMIT "unknown"
#endif

namespace sfsat {

namespace fs = std::filesystem;

// Every num_threads key of the stages.
nlohmann::json SubjectModelThreadKeys(int threads) {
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

StatusOr<SubjectModel> RunSubjectBuild(const SubjectBuildRun& o) {
  if (o.threads < 1) {
    return Status::Error("threads: expected >= 1, got " + std::to_string(o.threads));
  }
  SFSAT_RETURN_IF_ERROR(CheckSubjectDir(o.subject, o.options));
  // The sequences read are the inputs (the model may sit beside them in the
  // subject folder, as the demo writes it).
  std::vector<std::string> inputs = o.extra_inputs;
  inputs.push_back((fs::path(o.subject) / "turntable").string());
  for (const std::string& role : SubjectJointRoles(o.options)) {
    inputs.push_back((fs::path(o.subject) / ExerciseSequenceName(role)).string());
  }
  const OutputFolderOptions folder_options{.kind = "model", .inputs = inputs, .force = o.force};
  SFSAT_RETURN_IF_ERROR(CheckOutputTarget(o.output, folder_options));
  const auto log = [&](const std::string& message) {
    if (!o.quiet) std::cerr << "model build: " << message << "\n";
  };
  SubjectModelInputs in;
  // Absolute, so that the model names its reference sequence from anywhere.
  in.turntable_sequence =
      fs::absolute(fs::path(o.subject) / "turntable").lexically_normal().string();
  log("reading " + in.turntable_sequence);
  {
    SFSAT_ASSIGN_OR_RETURN(const SequenceReader reader,
                           SequenceReader::Open(in.turntable_sequence));
    SFSAT_ASSIGN_OR_RETURN(in.turntable, ReadTurntableInput(reader, {}, o.threads));
  }
  in.read_exercise = [&](const std::string& role) -> StatusOr<TurntableInput> {
    const std::string dir = (fs::path(o.subject) / ExerciseSequenceName(role)).string();
    SFSAT_ASSIGN_OR_RETURN(const SequenceReader reader, SequenceReader::Open(dir));
    return ReadTurntableInput(reader, {}, o.threads);
  };
  StatusOr<SubjectModel> subject = BuildSubjectModel(in, o.options, log);
  if (!subject.ok()) return subject.status();
  for (const std::string& warning : subject->warnings) {
    std::cerr << "model build: warning: " << warning << "\n";
  }
  SubjectOutputInfo info;
  info.subject_dir = o.subject;
  info.binary_ply = o.binary_ply;
  info.provenance = {{"generator", o.generator}, {"commit", SFSAT_GIT_COMMIT}};
  SFSAT_ASSIGN_OR_RETURN(OutputFolder folder, OutputFolder::Prepare(o.output, folder_options));
  SFSAT_RETURN_IF_ERROR(WriteSubjectModel(folder.path(), *subject, o.options, info));
  SFSAT_RETURN_IF_ERROR(folder.Commit());
  std::ostringstream line;
  line.precision(3);
  line << "wrote " << o.output << ": " << subject->model.points.size() << " points, "
       << subject->model.NumDof() << " DOF; " << subject->total_time_s << " s (shape "
       << subject->shape_time_s << " s, joints " << subject->joints_time_s << " s)";
  log(line.str());
  return subject;
}

}  // namespace sfsat
