// sfsat demo: the built-in default job.
//
// Renders the demo suite (scenarios/library/demo_suite.yaml: the modeling
// protocol and KICK, 8 cameras), builds and scores the visual hull and colored
// surface points of one KICK frame against ground truth, builds the oracle model
// from the turntable's first frame (with trunk segments at the spine and chest
// unless --rigid-torso), tracks KICK with it and scores the tracking, then builds
// the model from images alone (the exercises and the turntable, `sfsat model
// build`), scores it, tracks KICK with it too, and writes a summary (summary.md,
// summary.json) of what was done, how long it took and how accurate it was, the
// two models side by side.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "apps/command_flags.h"
#include "apps/command_registry.h"
#include "apps/pipeline/evaluate_hull.h"
#include "apps/pipeline/evaluate_track.h"
#include "apps/pipeline/render_scenario.h"
#include "apps/pipeline/subject_model_run.h"
#include "apps/pipeline/track_sequence.h"
#include "core/ground_truth/ground_truth.h"
#include "core/io/json_fields.h"
#include "core/io/text_file.h"
#include "core/model/articulated_model_io.h"
#include "core/util/format_fixed.h"
#include "metrics/model/model_evaluation.h"
#include "metrics/oracle/oracle_model.h"
#include "metrics/shape/reference_mesh.h"

namespace sfsat {
namespace {
namespace fs = std::filesystem;

struct DemoOptions {
  std::string output = "demo-out";
  std::string suite = "demo_suite";
  std::string hull_sequence = "kick";
  int hull_frame = 30;
  std::string model_sequence = "turntable";
  std::string track_sequence = "kick";
  bool no_track = false;
  // The oracle model's trunk segments (OracleModelOptions::trunk_joints): the
  // library's motions bend the spine and twist the chest, which the paper's rigid
  // torso cannot follow. --rigid-torso clears them.
  std::vector<std::string> trunk_joints = {"spine", "chest"};
  bool rigid_torso = false;
  bool no_estimated_model = false;
  RenderOverrides render;
};

// A summary row of both tracking evaluations: estimated, oracle.
void CompareRow(const std::string& label, const char* key, const nlohmann::json& estimated,
                const nlohmann::json& oracle, int digits, std::ostringstream* md) {
  const auto value = [&](const nlohmann::json& metrics) {
    const nlohmann::json& s = metrics.value("summary", nlohmann::json::object());
    return s.contains(key) && s[key].is_number() ? FormatFixed(s[key].get<double>(), digits)
                                                 : std::string("-");
  };
  *md << "| " << label << " | " << value(estimated) << " | " << value(oracle) << " |\n";
}

// The model from images: built from the suite's exercises and turntable, scored
// against the turntable's gt/, and the motion tracked and scored with it.
Status RunEstimatedModel(const DemoOptions& o, const std::string& track_sequence_dir,
                         const nlohmann::json& oracle_scores, nlohmann::json* summary,
                         std::ostringstream* md) {
  SubjectBuildRun build;
  build.subject = o.output;
  build.output = (fs::path(o.output) / "estimated_model").string();
  build.generator = "sfsat demo";
  build.force = true;
  std::cerr << "sfsat demo: the model from images (exercises and turntable)\n";
  SFSAT_ASSIGN_OR_RETURN(const SubjectModel subject, RunSubjectBuild(build));
  SFSAT_ASSIGN_OR_RETURN(const ArticulatedModel model, ReadArticulatedModel(build.output));
  const std::string reference = (fs::path(o.output) / "turntable").string();
  SFSAT_ASSIGN_OR_RETURN(const GroundTruth gt, ReadGroundTruthTables(reference + "/gt"));
  SFSAT_ASSIGN_OR_RETURN(const ReferenceMesh mesh, LoadReferenceMeshForFrame(reference, 0));
  SFSAT_ASSIGN_OR_RETURN(const ModelEvaluation model_scores,
                         EvaluateModel(model, gt, 0, mesh.mesh));
  TrackRunOptions track;
  track.model = build.output;
  track.sequence = track_sequence_dir;
  track.output = (fs::path(o.output) / (o.track_sequence + "_track_estimated")).string();
  std::cerr << "sfsat demo: tracking " << o.track_sequence << " with the model from images\n";
  SFSAT_ASSIGN_OR_RETURN(const TrackResult tracked, RunTrack(track));
  EvalTrackOptions eval;
  eval.track_dir = track.output;
  eval.sequence = track_sequence_dir;
  eval.plots = true;
  SFSAT_ASSIGN_OR_RETURN(const TrackEvaluationRun scores, RunTrackEvaluation(eval));
  (*summary)["estimated_model"] = ModelEvaluationToJson(model_scores);
  (*summary)["estimated_model"]["build_time_s"] = subject.total_time_s;
  (*summary)["estimated_track_evaluation"] = scores.metrics;
  *md << "\n## The model from images (" << model.NumDof() << " DOF, built in "
      << FormatFixed(subject.total_time_s, 1) << " s)\n\n"
      << "Outputs: " << build.output << " (modeling/: per joint, registration, pictures)\n\n"
      << "```\n"
      << ModelEvaluationTable(model_scores, nullptr,
                              {{"shoulder_height_mm", subject.symmetry.shoulder_height_mm},
                               {"hip_height_mm", subject.symmetry.hip_height_mm},
                               {"upper_arm_length_mm", subject.symmetry.upper_arm_length_mm},
                               {"thigh_length_mm", subject.symmetry.thigh_length_mm}},
                              build.output + " against " + reference + " frame 0")
      << "```\n"
      << "\n## Tracking " << o.track_sequence << ": the model from images beside the oracle\n\n"
      << "| | model from images | oracle model |\n|---|---|---|\n";
  CompareRow("joint rotation RMS (deg)", "joint_geodesic_rms_deg", scores.metrics, oracle_scores, 2,
             md);
  CompareRow("joint rotation max (deg)", "joint_geodesic_max_deg", scores.metrics, oracle_scores, 2,
             md);
  CompareRow("torso rotation RMS (deg)", "torso_geodesic_rms_deg", scores.metrics, oracle_scores, 2,
             md);
  CompareRow("MPJPE mean (mm)", "mpjpe_mean_mm", scores.metrics, oracle_scores, 1, md);
  CompareRow("PA-MPJPE mean (mm)", "pa_mpjpe_mean_mm", scores.metrics, oracle_scores, 1, md);
  CompareRow("lost frames", "num_lost_frames", scores.metrics, oracle_scores, 0, md);
  *md << "\nOutputs: " << track.output << "\n\n```\n" << scores.table << "```\n";
  return Status::Ok();
}

Status RunDemo(const DemoOptions& o) {
  std::cerr << "sfsat demo: rendering suite '" << o.suite << "' into " << o.output << "\n";
  SFSAT_ASSIGN_OR_RETURN(const std::vector<RenderedSequence> sequences,
                         RenderSuite(o.suite, o.output, o.render));

  nlohmann::json summary;
  summary["suite"] = o.suite;
  std::ostringstream md;
  md << "# sfsat demo\n\n## Rendered sequences\n\n"
     << "| sequence | frames | cameras | total s | render camera-frames/s |\n"
     << "|---|---|---|---|---|\n";
  const RenderedSequence* hull_sequence = nullptr;
  const RenderedSequence* model_sequence = nullptr;
  const RenderedSequence* track_sequence = nullptr;
  for (const RenderedSequence& seq : sequences) {
    summary["sequences"].push_back(
        {{"name", seq.name},
         {"dir", seq.dir},
         {"frames", seq.summary.num_frames},
         {"cameras", seq.summary.num_cameras},
         {"total_s", seq.summary.total_seconds},
         {"render_camera_frames_per_s", seq.summary.render_camera_frames_per_s}});
    md << "| " << seq.name << " | " << seq.summary.num_frames << " | " << seq.summary.num_cameras
       << " | " << FormatFixed(seq.summary.total_seconds, 1) << " | "
       << FormatFixed(seq.summary.render_camera_frames_per_s, 0) << " |\n";
    if (seq.name == o.hull_sequence) hull_sequence = &seq;
    if (seq.name == o.model_sequence) model_sequence = &seq;
    if (seq.name == o.track_sequence) track_sequence = &seq;
  }
  if (hull_sequence == nullptr) {
    return Status::Error("the suite has no sequence named '" + o.hull_sequence + "'");
  }

  EvalHullOptions hull;
  hull.sequence = hull_sequence->dir;
  hull.frame = std::min(o.hull_frame, hull_sequence->summary.num_frames - 1);
  // Beside the sequence, not inside it: no command writes into its input.
  hull.output = (fs::path(o.output) / (o.hull_sequence + "_eval_hull")).string();
  std::cerr << "sfsat demo: visual hull + CSPs of " << o.hull_sequence << " frame " << hull.frame
            << "\n";
  SFSAT_ASSIGN_OR_RETURN(const HullEvaluationRun run, RunHullEvaluation(hull));
  summary["hull_evaluation"] = run.metrics;
  md << "\n## Shape from silhouette, " << o.hull_sequence << " frame " << hull.frame << "\n\n"
     << "```\n"
     << run.table << "```\n";

  if (!o.no_track) {
    if (model_sequence == nullptr || track_sequence == nullptr) {
      return Status::Error("the suite needs sequences '" + o.model_sequence + "' and '" +
                           o.track_sequence + "' for tracking (or pass --no-track)");
    }
    // The oracle model from the reference pose, then the motion tracked with it.
    const std::string model_dir = (fs::path(o.output) / "model").string();
    OracleModelOptions oracle;
    if (!o.rigid_torso) oracle.trunk_joints = o.trunk_joints;
    std::cerr << "sfsat demo: oracle model from " << o.model_sequence << " frame 0";
    for (const std::string& role : oracle.trunk_joints) std::cerr << ", trunk joint " << role;
    std::cerr << "\n";
    SFSAT_ASSIGN_OR_RETURN(const ArticulatedModel model,
                           BuildOracleModel(model_sequence->dir, 0, oracle));
    SFSAT_RETURN_IF_ERROR(WriteArticulatedModel(model_dir, model));
    TrackRunOptions track;
    track.model = model_dir;
    track.sequence = track_sequence->dir;
    track.output = (fs::path(o.output) / (o.track_sequence + "_track")).string();
    std::cerr << "sfsat demo: tracking " << o.track_sequence << "\n";
    SFSAT_ASSIGN_OR_RETURN(const TrackResult tracked, RunTrack(track));
    EvalTrackOptions eval;
    eval.track_dir = track.output;
    eval.sequence = track_sequence->dir;
    eval.plots = true;
    SFSAT_ASSIGN_OR_RETURN(const TrackEvaluationRun scores, RunTrackEvaluation(eval));
    summary["track_evaluation"] = scores.metrics;
    md << "\n## Tracking " << o.track_sequence << " with the oracle model (" << model.NumDof()
       << " DOF, " << tracked.frames.size() << " frames)\n\n"
       << "Outputs: " << track.output << " (state.csv, motion.bvh, overlays/, plots/)\n\n"
       << "```\n"
       << scores.table << "```\n";
    if (!o.no_estimated_model) {
      SFSAT_RETURN_IF_ERROR(
          RunEstimatedModel(o, track_sequence->dir, scores.metrics, &summary, &md));
    }
  }

  const fs::path out(o.output);
  SFSAT_RETURN_IF_ERROR(WriteTextFile((out / "summary.json").string(), JsonText(summary) + "\n"));
  std::ofstream md_file(out / "summary.md");
  md_file << md.str();
  if (!md_file) return Status::Error((out / "summary.md").string() + ": cannot write");
  std::cout << md.str();
  std::cerr << "sfsat demo: done; see " << (out / "summary.md").string() << " and the contact "
            << "sheets " << o.output << "/<sequence>/contact_sheet.png\n";
  return Status::Ok();
}

void SetUp(CLI::App& cmd, CommandAction* action) {
  auto o = std::make_shared<DemoOptions>();
  cmd.add_option("-o,--output", o->output, "Output directory")->capture_default_str();
  cmd.add_option("--suite", o->suite, "Suite to render (file or library name)")
      ->capture_default_str();
  cmd.add_option("--hull-sequence", o->hull_sequence, "Sequence whose hull is scored")
      ->capture_default_str();
  cmd.add_option("--hull-frame", o->hull_frame, "Frame whose hull is scored")
      ->capture_default_str();
  cmd.add_option("--model-sequence", o->model_sequence,
                 "Sequence whose frame 0 gives the oracle model")
      ->capture_default_str();
  cmd.add_option("--track-sequence", o->track_sequence, "Sequence to track")->capture_default_str();
  cmd.add_flag("--no-track", o->no_track, "Skip the oracle model, tracking and its scores");
  cmd.add_option("--trunk-joints", o->trunk_joints,
                 "Torso joints at which the oracle model splits the torso, bottom up")
      ->delimiter(',')
      ->capture_default_str();
  cmd.add_flag("--no-estimated-model", o->no_estimated_model,
               "Skip the model from images (the exercises, `sfsat model build`) and its tracking");
  cmd.add_flag("--rigid-torso", o->rigid_torso,
               "The paper's model: one rigid torso (22 DOF), no trunk segments");
  AddRenderOverrideOptions(cmd, &o->render);
  *action = [o]() { return RunDemo(*o); };
}

}  // namespace
}  // namespace sfsat

SFSAT_REGISTER_COMMAND(demo,
                       "The built-in default job: render the demo suite, score a visual hull, "
                       "track KICK with the oracle model and with the model built from images, "
                       "and score both against ground truth",
                       sfsat::SetUp);
