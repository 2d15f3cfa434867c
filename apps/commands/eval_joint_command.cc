// sfsat eval joint DIR SEQUENCE [-o DIR]: scores one joint of `sfsat model joint`
// against the exercise sequence's gt/ (metrics/joint/joint_evaluation.h);
// metrics.json plus a printed table.
#include <filesystem>
#include <iostream>
#include <memory>

#include "apps/command_flags.h"
#include "apps/eval_subcommands.h"
#include "core/ground_truth/ground_truth.h"
#include "core/io/json_fields.h"
#include "core/io/output_folder.h"
#include "core/io/text_file.h"
#include "core/sequence/sequence.h"
#include "metrics/joint/joint_evaluation.h"
#include "metrics/shape/reference_mesh.h"

namespace sfsat {
namespace {

struct EvalJointOptions {
  std::string joint_dir;
  std::string sequence;
  std::string output;
  bool force = false;
};

Status RunEvalJoint(const EvalJointOptions& o) {
  SFSAT_ASSIGN_OR_RETURN(const JointDirectory joint, ReadJointDirectory(o.joint_dir));
  SFSAT_RETURN_IF_ERROR(SequenceReader::Open(o.sequence).status());
  SFSAT_ASSIGN_OR_RETURN(const GroundTruth gt, ReadGroundTruthTables(o.sequence + "/gt"));
  SFSAT_ASSIGN_OR_RETURN(const ReferenceMesh mesh,
                         LoadReferenceMeshForFrame(o.sequence, joint.frames.front().frame));
  SFSAT_ASSIGN_OR_RETURN(const JointEvaluation evaluation, EvaluateJoint(joint, gt, mesh.mesh));
  std::cout << JointEvaluationTable(evaluation, joint, o.sequence + "  " + joint.joint);
  if (!o.output.empty()) {
    nlohmann::json metrics = JointEvaluationToJson(evaluation, joint);
    metrics["joint_dir"] = o.joint_dir;
    metrics["sequence"] = o.sequence;
    SFSAT_RETURN_IF_ERROR(WriteJsonOutputFolder(
        o.output,
        {.kind = "joint evaluation", .inputs = {o.joint_dir, o.sequence}, .force = o.force},
        "metrics.json", metrics));
    std::cerr << "eval joint: wrote " << o.output << "/metrics.json\n";
  }
  return Status::Ok();
}

void SetUpEvalJoint(CLI::App& cmd, CommandAction* action) {
  auto o = std::make_shared<EvalJointOptions>();
  cmd.add_option("joint", o->joint_dir, "Output directory of sfsat model joint")->required();
  cmd.add_option("sequence", o->sequence, "The exercise sequence (with gt/)")->required();
  cmd.add_option("-o,--output", o->output, "Write metrics.json here");
  AddForceFlag(cmd, &o->force);
  *action = [o]() { return RunEvalJoint(*o); };
}

}  // namespace
}  // namespace sfsat

SFSAT_REGISTER_EVAL_SUBCOMMAND(joint,
                               "Score one joint (sfsat model joint) against the exercise's gt/",
                               ::sfsat::SetUpEvalJoint);
