// sfsat model joint EXERCISE_SEQ --joint ROLE -o DIR: one joint by articulated
// SFS across time (tracker/model/one_joint_sfs.h) from the sequence of a modeling
// exercise in which only that joint moves. Writes the directory of
// docs/joint_format.md. Options are keys (`--options-table`), set with --config
// and --set.
#include "apps/commands/model_joint_command.h"

#include <iostream>
#include <memory>
#include <sstream>

#include "apps/command_flags.h"
#include "apps/pipeline/option_sources.h"
#include "core/io/option_fields.h"
#include "core/io/output_folder.h"
#include "core/sequence/sequence.h"
#include "tracker/model/joint_output.h"
#include "tracker/model/one_joint_sfs.h"
#include "tracker/model/subject_model.h"

#ifndef SFSAT_GIT_COMMIT
#define SFSAT_GIT_COMMIT "unknown"
#endif

namespace sfsat {
namespace {

struct ModelJointOptions {
  std::string sequence;
  std::string output;
  std::string joint;
  OptionSources sources;
  int threads = 2;
  bool ascii = false, quiet = false;
  bool force = false;
};

const std::vector<std::string>& ExerciseJoints() {
  static const std::vector<std::string> joints = {"left_shoulder", "right_shoulder", "left_elbow",
                                                  "right_elbow",   "left_hip",       "right_hip",
                                                  "left_knee",     "right_knee",     "spine"};
  return joints;
}

std::string OptionsTable() { return OptionsTableMarkdown(OptionRows(OneJointOptions())); }

Status RunModelJoint(const ModelJointOptions& o) {
  if (o.threads < 1)
    return Status::Error("--threads: expected >= 1, got " + std::to_string(o.threads));
  OptionSources sources = o.sources;
  nlohmann::json& flags = sources.flags;
  flags["num_threads"] = o.threads;
  flags["alignment"]["num_threads"] = o.threads;
  for (const char* stage : {"prepare", "hull", "edges", "csps"}) {
    flags["frames"]["sfs"][stage]["num_threads"] = o.threads;
  }
  OneJointOptions options;
  SFSAT_RETURN_IF_ERROR(
      ApplyOptionSources(sources, &options).WithContext("sfsat model joint options"));
  const auto log = [&](const std::string& message) {
    if (!o.quiet) std::cerr << "model joint: " << message << "\n";
  };
  const OutputFolderOptions folder_options{
      .kind = "joint", .inputs = {o.sequence, o.sources.config_file}, .force = o.force};
  SFSAT_RETURN_IF_ERROR(CheckOutputTarget(o.output, folder_options));
  SFSAT_ASSIGN_OR_RETURN(const SequenceReader reader, SequenceReader::Open(o.sequence));
  log("reading " + o.sequence);
  SFSAT_ASSIGN_OR_RETURN(const TurntableInput input, ReadTurntableInput(reader, {}, o.threads));
  const JointKind kind = KindOfJointRole(o.joint);
  log(o.joint + " (" + JointKindName(kind) + " joint) from " + std::to_string(input.frames.size()) +
      " frames x " + std::to_string(input.rig().size()) + " cameras");
  StatusOr<OneJointResult> result = EstimateOneJoint(input, kind, options, log);
  if (!result.ok()) return result.status().WithContext(o.joint);
  const JointEstimate& j = result->joint;
  std::ostringstream line;
  line.precision(4);
  line << o.joint << " at (" << j.centre_m.transpose() << ") m";
  if (kind == JointKind::kHinge) line << ", axis (" << j.axis.transpose() << ")";
  line << "; range " << j.conditioning.range_deg << " deg, rank " << j.conditioning.rank
       << ", residual " << j.residual_rms_mm << " mm; " << result->num_moving << " of "
       << result->reference_points.size() << " points move; " << result->total_time_s << " s";
  log(line.str());
  JointOutputInfo info;
  info.joint = o.joint;
  info.sequence = o.sequence;
  info.binary_ply = !o.ascii;
  info.provenance = {{"generator", "sfsat model joint"}, {"commit", SFSAT_GIT_COMMIT}};
  SFSAT_ASSIGN_OR_RETURN(OutputFolder folder, OutputFolder::Prepare(o.output, folder_options));
  SFSAT_RETURN_IF_ERROR(WriteOneJoint(folder.path(), *result, options, info));
  SFSAT_RETURN_IF_ERROR(folder.Commit());
  log("wrote " + o.output);
  return Status::Ok();
}

}  // namespace

void SetUpModelJoint(CLI::App& cmd, CommandAction* action) {
  auto o = std::make_shared<ModelJointOptions>();
  cmd.add_option("sequence", o->sequence,
                 "Sequence of the joint's exercise (e.g. calib_right_elbow)")
      ->required();
  cmd.add_option("--joint", o->joint,
                 "The joint the exercise moves (spine: the waist exercise, calib_waist)")
      ->required()
      ->check(CLI::IsMember(ExerciseJoints()));
  cmd.add_option("-o,--output", o->output, "Output directory (docs/joint_format.md)")->required();
  AddOptionSourceFlags(cmd, &o->sources, "outside_silhouette_px=4");
  AddOptionsTableFlag(cmd, OptionsTable);
  cmd.add_option("--threads", o->threads, "Worker threads of reading and every stage")
      ->capture_default_str();
  cmd.add_flag("--ascii", o->ascii, "Write ASCII PLY instead of binary");
  cmd.add_flag("-q,--quiet", o->quiet, "No progress output");
  AddForceFlag(cmd, &o->force);
  *action = [o]() { return RunModelJoint(*o); };
}

}  // namespace sfsat
