// sfsat eval model MODEL SUBJECT_DIR [-o DIR]: scores an articulated model
// against the ground truth of its reference frame, SUBJECT_DIR/turntable at the
// frame the model's provenance names (metrics/model/model_evaluation.h), with
// the oracle model of the same frame scored beside it; metrics.json plus a
// printed table.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "apps/command_flags.h"
#include "apps/eval_subcommands.h"
#include "core/ground_truth/ground_truth.h"
#include "core/io/json_fields.h"
#include "core/io/output_folder.h"
#include "core/io/text_file.h"
#include "core/model/articulated_model_io.h"
#include "core/skeleton/body_model.h"
#include "metrics/model/model_evaluation.h"
#include "metrics/oracle/oracle_model.h"
#include "metrics/shape/reference_mesh.h"

namespace sfsat {
namespace {

namespace fs = std::filesystem;

struct EvalModelOptions {
  std::string model_dir;
  std::string subject;
  std::string output;
  double near_joint_mm = 30.0;
  bool no_oracle = false;
  bool force = false;
};

// modeling/modeling.json's symmetry residuals, when the model has them.
StatusOr<nlohmann::json> SymmetryResiduals(const std::string& model_dir) {
  const fs::path path = fs::path(model_dir) / "modeling" / "modeling.json";
  if (!fs::exists(path)) return nlohmann::json();
  SFSAT_ASSIGN_OR_RETURN(const std::string text, ReadTextFile(path.string()));
  SFSAT_ASSIGN_OR_RETURN(const nlohmann::json j, ParseJsonText(text, path.string()));
  if (!j.is_object()) {
    return Status::Error(path.string() + ": expected a JSON object");
  }
  return j.value("symmetry_residuals", nlohmann::json());
}

Status RunEvalModel(const EvalModelOptions& o) {
  SFSAT_ASSIGN_OR_RETURN(const ArticulatedModel model, ReadArticulatedModel(o.model_dir));
  int frame = 0;
  if (model.provenance.is_object() && model.provenance.contains("frame")) {
    if (!model.provenance["frame"].is_number_integer()) {
      return Status::Error(o.model_dir + "/model.json: provenance.frame: expected an integer");
    }
    frame = model.provenance["frame"].get<int>();
  }
  const std::string sequence = (fs::path(o.subject) / "turntable").string();
  SFSAT_ASSIGN_OR_RETURN(const GroundTruth gt, ReadGroundTruthTables(sequence + "/gt"));
  SFSAT_ASSIGN_OR_RETURN(const ReferenceMesh mesh, LoadReferenceMeshForFrame(sequence, frame));
  ModelEvaluationOptions options;
  options.near_joint_m = o.near_joint_mm * 1e-3;
  SFSAT_ASSIGN_OR_RETURN(const ModelEvaluation estimate,
                         EvaluateModel(model, gt, frame, mesh.mesh, options));
  std::optional<ModelEvaluation> oracle;
  if (!o.no_oracle) {
    std::cerr << "eval model: building the oracle model of " << sequence << " frame " << frame
              << " to score beside it\n";
    // The oracle with the model's trunk segments, so that every joint has a line.
    OracleModelOptions oracle_options;
    for (const ModelPart& part : model.parts) {
      const std::string role = TrunkSegmentRole(part.name);
      if (!role.empty()) oracle_options.trunk_joints.push_back(role);
    }
    SFSAT_ASSIGN_OR_RETURN(const ArticulatedModel oracle_model,
                           BuildOracleModel(sequence, frame, oracle_options));
    SFSAT_ASSIGN_OR_RETURN(oracle, EvaluateModel(oracle_model, gt, frame, mesh.mesh, options));
  }
  SFSAT_ASSIGN_OR_RETURN(const nlohmann::json symmetry, SymmetryResiduals(o.model_dir));
  const std::string table = ModelEvaluationTable(
      estimate, oracle ? &*oracle : nullptr, symmetry,
      o.model_dir + " against " + sequence + " frame " + std::to_string(frame));
  std::cout << table;
  if (!o.output.empty()) {
    nlohmann::json metrics = {{"model", o.model_dir},
                              {"subject", o.subject},
                              {"reference_sequence", sequence},
                              {"reference_frame", frame},
                              {"builder", model.provenance.value("builder", "")},
                              {"estimate", ModelEvaluationToJson(estimate)},
                              {"symmetry_residuals", symmetry}};
    if (oracle) metrics["oracle"] = ModelEvaluationToJson(*oracle);
    SFSAT_ASSIGN_OR_RETURN(OutputFolder folder,
                           OutputFolder::Prepare(o.output, {.kind = "model evaluation",
                                                            .inputs = {o.model_dir, o.subject},
                                                            .force = o.force}));
    SFSAT_RETURN_IF_ERROR(WriteTextFile((fs::path(folder.path()) / "metrics.json").string(),
                                        JsonText(metrics) + "\n"));
    SFSAT_RETURN_IF_ERROR(WriteTextFile((fs::path(folder.path()) / "table.txt").string(), table));
    SFSAT_RETURN_IF_ERROR(folder.Commit());
    std::cerr << "eval model: wrote " << o.output << "/metrics.json\n";
  }
  return Status::Ok();
}

void SetUpEvalModel(CLI::App& cmd, CommandAction* action) {
  auto o = std::make_shared<EvalModelOptions>();
  cmd.add_option("model", o->model_dir, "Model directory (sfsat model build or oracle)")
      ->required();
  cmd.add_option("subject", o->subject, "Subject folder whose turntable/ has gt/")->required();
  cmd.add_option("-o,--output", o->output, "Write metrics.json and table.txt here");
  cmd.add_option("--near-joint-mm", o->near_joint_mm,
                 "Points this close to a true joint centre are counted apart")
      ->capture_default_str();
  cmd.add_flag("--no-oracle", o->no_oracle, "Do not score the oracle model beside it");
  AddForceFlag(cmd, &o->force);
  *action = [o]() { return RunEvalModel(*o); };
}

}  // namespace
}  // namespace sfsat

SFSAT_REGISTER_EVAL_SUBCOMMAND(model,
                               "Score a model (sfsat model build) against the turntable's gt/ "
                               "at its reference frame, beside the oracle model",
                               ::sfsat::SetUpEvalModel);
