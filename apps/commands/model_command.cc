// sfsat model oracle SEQUENCE --frame N -o MODEL: the oracle articulated model
// (metrics/oracle/oracle_model.h), built from the sequence's ground truth, written
// in the model format of docs/model_format.md. The paper's modeling pipeline adds
// further subcommands: `shape` (apps/commands/model_shape_command.h), `joint`
// (apps/commands/model_joint_command.h) and `build`, the whole model
// (apps/commands/model_build_command.h).
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "apps/command_flags.h"
#include "apps/command_registry.h"
#include "apps/commands/model_build_command.h"
#include "apps/commands/model_joint_command.h"
#include "apps/commands/model_shape_command.h"
#include "core/io/output_folder.h"
#include "core/model/articulated_model_io.h"
#include "metrics/oracle/oracle_model.h"

namespace sfsat {
namespace {

struct OracleCommandOptions {
  std::string sequence;
  std::string output;
  int frame = 0;
  double spacing_mm = 5.0;
  unsigned seed = 1;
  std::vector<std::string> trunk_joints;
  bool force = false;
};

Status RunOracle(const OracleCommandOptions& o) {
  OracleModelOptions options;
  options.spacing_m = o.spacing_mm * 1e-3;
  options.seed = o.seed;
  options.trunk_joints = o.trunk_joints;
  std::cerr << "model oracle: " << o.sequence << " frame " << o.frame << ", points every "
            << o.spacing_mm << " mm";
  for (const std::string& role : o.trunk_joints) std::cerr << ", trunk joint " << role;
  std::cerr << "\n";
  const OutputFolderOptions output{.kind = "model", .inputs = {o.sequence}, .force = o.force};
  SFSAT_RETURN_IF_ERROR(CheckOutputTarget(o.output, output));
  SFSAT_ASSIGN_OR_RETURN(const ArticulatedModel model,
                         BuildOracleModel(o.sequence, o.frame, options));
  SFSAT_ASSIGN_OR_RETURN(OutputFolder folder, OutputFolder::Prepare(o.output, output));
  SFSAT_RETURN_IF_ERROR(WriteArticulatedModel(folder.path(), model));
  SFSAT_RETURN_IF_ERROR(folder.Commit());
  std::cerr << "model oracle: wrote " << o.output << ": " << model.parts.size() << " parts, "
            << model.joints.size() << " joints (" << model.NumDof() << " DOF), "
            << model.points.size() << " points, " << model.reference_cameras.size()
            << " reference views\n";
  return Status::Ok();
}

void SetUp(CLI::App& cmd, CommandAction* action) {
  cmd.require_subcommand(1);
  CLI::App* oracle =
      cmd.add_subcommand("oracle", "Build the oracle model from a sequence's ground truth (gt/)");
  auto o = std::make_shared<OracleCommandOptions>();
  oracle->add_option("sequence", o->sequence, "Sequence directory with gt/ (e.g. a turntable)")
      ->required();
  oracle->add_option("--frame", o->frame, "Frame showing the reference pose")
      ->capture_default_str();
  oracle->add_option("-o,--output", o->output, "Model directory to write")->required();
  oracle->add_option("--spacing-mm", o->spacing_mm, "Surface point spacing (mm)")
      ->capture_default_str();
  oracle->add_option("--seed", o->seed, "Seed of the surface sampler")->capture_default_str();
  AddForceFlag(*oracle, &o->force);
  oracle
      ->add_option("--trunk-joints", o->trunk_joints,
                   "Split the torso at these torso joints, bottom up (e.g. spine,chest): each "
                   "segment turns on a 3-DOF ball joint (beyond the paper's rigid torso)")
      ->delimiter(',');
  CLI::App* shape = cmd.add_subcommand(
      "shape", "Body shape from a turntable sequence: rigid SFS across time (Part II §2.3)");
  auto shape_action = std::make_shared<CommandAction>();
  SetUpModelShape(*shape, shape_action.get());
  CLI::App* joint = cmd.add_subcommand(
      "joint", "One joint from its exercise sequence: articulated SFS across time (Part II §2.2)");
  auto joint_action = std::make_shared<CommandAction>();
  SetUpModelJoint(*joint, joint_action.get());
  CLI::App* build = cmd.add_subcommand(
      "build",
      "The whole model from a subject folder: shape, joints, registration, merge (Part II §2)");
  auto build_action = std::make_shared<CommandAction>();
  SetUpModelBuild(*build, build_action.get());
  *action = [o, shape, shape_action, joint, joint_action, build, build_action]() {
    if (shape->parsed()) return (*shape_action)();
    if (joint->parsed()) return (*joint_action)();
    if (build->parsed()) return (*build_action)();
    return RunOracle(*o);
  };
}

}  // namespace
}  // namespace sfsat

SFSAT_REGISTER_COMMAND(model,
                       "Build an articulated model (oracle: from ground truth; build: from images "
                       "of a subject; shape: the body shape from a turntable; joint: one joint "
                       "from its exercise)",
                       sfsat::SetUp);
