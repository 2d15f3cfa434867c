#include "metrics/report/track_metrics_json.h"

#include <algorithm>
#include <cmath>

namespace sfsat {
namespace {

using nlohmann::json;

json Number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json Series(const std::vector<double>& values) {
  json out = json::array();
  for (double v : values) out.push_back(Number(v));
  return out;
}

// {<prefix>rms_<unit>, <prefix>mean_<unit>, <prefix>median_<unit>, <prefix>max_<unit>}
void AddStats(const ErrorStats& s, const std::string& prefix, const std::string& unit, json* out) {
  (*out)[prefix + "rms_" + unit] = s.rms;
  (*out)[prefix + "mean_" + unit] = s.mean_abs;
  (*out)[prefix + "median_" + unit] = s.median_abs;
  (*out)[prefix + "max_" + unit] = s.max;
}

std::string Fixed(double v, int decimals) {
  return std::isfinite(v) ? FormatFixed(v, decimals) : std::string("n/a");
}

// A joint's rotation: geodesic error, and its split by what the joint can represent.
json RotationJson(const JointRotationError& r) {
  json item = {{"type", r.type}};
  AddStats(r.geodesic_stats, "geodesic_", "deg", &item);
  item["geodesic_deg"] = Series(r.geodesic_error_deg);
  AddStats(r.representable_stats, "representable_", "deg", &item);
  if (r.type == "hinge") {
    AddStats(r.flexion_stats, "flexion_error_", "deg", &item);
    item["flexion_error_deg"] = Series(r.flexion_error_deg);
    AddStats(r.off_axis_truth_stats, "off_axis_truth_", "deg", &item);
    item["off_axis_truth_deg"] = Series(r.off_axis_truth_deg);
    AddStats(r.off_axis_error_stats, "off_axis_error_", "deg", &item);
  } else if (r.type == "ball" && std::any_of(r.swing_error_deg.begin(), r.swing_error_deg.end(),
                                             [](double v) { return std::isfinite(v); })) {
    // A ball joint without a bone axis (no joint or end site on its child part)
    // has no swing or twist: the fields are left out rather than written as null.
    AddStats(r.swing_stats, "swing_error_", "deg", &item);
    item["swing_error_deg"] = Series(r.swing_error_deg);
    AddStats(r.twist_stats, "twist_error_", "deg", &item);
    item["twist_error_deg"] = Series(r.twist_error_deg);
  }
  return item;
}

// The sections every scored motion has (the tracker's and the floor's): summary,
// rotation, dof, torso_pivot, position, unmatched_roles, mpjpe, pa_mpjpe, lost.
void AddMotionErrors(const MotionErrors& e, int num_frames, json* out) {
  json& j = *out;
  int num_intervals = 0, num_lost = 0;
  for (const LimbLostResult& limb : e.limbs) {
    num_intervals += static_cast<int>(limb.intervals.size());
    num_lost += limb.num_lost_frames;
  }
  json summary = {{"num_frames", num_frames}};
  AddStats(e.joint_geodesic_stats, "joint_geodesic_", "deg", &summary);
  AddStats(e.joint_representable_stats, "joint_representable_", "deg", &summary);
  if (!e.rotations.empty()) {
    summary["torso_geodesic_rms_deg"] = e.rotations[0].geodesic_stats.rms;
    summary["torso_geodesic_max_deg"] = e.rotations[0].geodesic_stats.max;
  }
  summary["torso_pivot_error_mean_mm"] = e.torso_pivot_stats.mean_abs;
  summary["torso_pivot_error_max_mm"] = e.torso_pivot_stats.max;
  summary["mpjpe_mean_mm"] = e.mpjpe_stats.mean_abs;
  summary["mpjpe_median_mm"] = e.mpjpe_stats.median_abs;
  summary["mpjpe_max_mm"] = e.mpjpe_stats.max;
  summary["pa_mpjpe_mean_mm"] = e.pa_mpjpe_stats.mean_abs;
  summary["pa_mpjpe_median_mm"] = e.pa_mpjpe_stats.median_abs;
  summary["pa_mpjpe_max_mm"] = e.pa_mpjpe_stats.max;
  summary["num_lost_intervals"] = num_intervals;
  summary["num_lost_frames"] = num_lost;
  j["summary"] = summary;

  json rotation = json::object();
  for (const JointRotationError& r : e.rotations) rotation[r.role] = RotationJson(r);
  j["rotation"] = rotation;
  json dof = json::object();
  for (const DofSeries& d : e.dofs) {
    json item = {{"block", d.block}, {"unit", d.unit}};
    item["error_rms_" + d.unit] = d.error_stats.rms;
    item["error_mean_" + d.unit] = d.error_stats.mean;
    item["error_mean_abs_" + d.unit] = d.error_stats.mean_abs;
    item["error_max_" + d.unit] = d.error_stats.max;
    dof[d.name] = item;
  }
  j["dof"] = dof;
  j["torso_pivot"] = {{"error_mean_mm", e.torso_pivot_stats.mean_abs},
                      {"error_median_mm", e.torso_pivot_stats.median_abs},
                      {"error_max_mm", e.torso_pivot_stats.max},
                      {"error_mm", Series(e.torso_pivot_error_mm)}};
  json position = json::object();
  for (const PositionError& p : e.positions) {
    position[p.role] = {{"error_mean_mm", p.stats.mean_abs},
                        {"error_median_mm", p.stats.median_abs},
                        {"error_max_mm", p.stats.max}};
  }
  j["position"] = position;
  j["unmatched_roles"] = e.unmatched_roles;
  j["mpjpe"] = {{"mean_mm", e.mpjpe_stats.mean_abs},
                {"median_mm", e.mpjpe_stats.median_abs},
                {"max_mm", e.mpjpe_stats.max},
                {"per_frame_mm", Series(e.mpjpe_mm)}};
  j["pa_mpjpe"] = {{"mean_mm", e.pa_mpjpe_stats.mean_abs},
                   {"median_mm", e.pa_mpjpe_stats.median_abs},
                   {"max_mm", e.pa_mpjpe_stats.max},
                   {"num_frames", e.pa_mpjpe_stats.count},
                   {"per_frame_mm", Series(e.pa_mpjpe_mm)}};
  json lost = json::object();
  for (const LimbLostResult& limb : e.limbs) {
    json intervals = json::array();
    for (const LostInterval& interval : limb.intervals) {
      intervals.push_back(
          {{"first_frame", interval.first_frame},
           {"last_frame", interval.last_frame},
           {"num_frames", interval.num_frames},
           {"recovery_frame",
            interval.recovery_frame ? json(*interval.recovery_frame) : json(nullptr)}});
    }
    lost[limb.limb] = {
        {"roles", limb.roles}, {"num_lost_frames", limb.num_lost_frames}, {"intervals", intervals}};
  }
  j["lost"] = lost;
}

}  // namespace

json TrackEvaluationToJson(const TrackEvaluation& e) {
  json j;
  j["frames"] = e.frames;
  const int num_frames = static_cast<int>(e.frames.size());
  AddMotionErrors(e, num_frames, &j);
  if (e.floor) {
    const RepresentationFloorResult& f = *e.floor;
    json floor;
    AddMotionErrors(f.errors, num_frames, &floor);
    int max_iterations = 0;
    for (int n : f.iterations) max_iterations = std::max(max_iterations, n);
    std::vector<double> iterations(f.iterations.begin(), f.iterations.end());
    floor["fit"] = {{"median_ms", f.median_fit_ms},
                    {"max_ms", f.max_fit_ms},
                    {"total_s", f.total_fit_s},
                    {"median_iterations", ComputeErrorStats(iterations).median_abs},
                    {"max_iterations", max_iterations},
                    {"num_not_converged", f.num_not_converged},
                    {"rms_residual_max_mm", ComputeErrorStats(f.fit_rms_mm).max},
                    {"rms_residual_mm", Series(f.fit_rms_mm)}};
    j["floor"] = floor;
  } else {
    j["floor"] = nullptr;
  }
  const TrackTiming& t = e.timing;
  j["timing"] = {{"num_frames", t.num_frames},
                 {"num_ok", t.num_ok},
                 {"num_reinitialised", t.num_reinitialised},
                 {"num_failed", t.num_failed},
                 {"median_total_ms", t.median_total_ms},
                 {"median_prepare_ms", t.median_prepare_ms},
                 {"median_sfs_ms", t.median_sfs_ms},
                 {"median_align_ms", t.median_align_ms},
                 {"total_s", t.total_s},
                 {"median_lm_iterations", t.median_lm_iterations},
                 {"median_final_cost", t.median_final_cost}};
  j["options"] = {{"lost_position_error_mm", e.options.lost_position_error_mm},
                  {"lost_rotation_error_deg", e.options.lost_rotation_error_deg},
                  {"lost_rotation_rule", LostRotationRuleName(e.options.lost_rotation_rule)},
                  {"lost_min_frames", e.options.lost_min_frames},
                  {"representation_floor", e.options.representation_floor},
                  {"floor_max_iterations", e.options.floor.max_iterations}};
  return j;
}

namespace {

std::string RmsMax(const ErrorStats& s) { return Fixed(s.rms, 2) + " / " + Fixed(s.max, 2); }

// " (floor RMS / max)" of the floor's matching series, or "" without a floor.
std::string FloorRmsMax(const TrackEvaluation& e, size_t rotation,
                        ErrorStats JointRotationError::*stats) {
  if (!e.floor) return "";
  return " (floor " + RmsMax(e.floor->errors.rotations[rotation].*stats) + ")";
}

void AddRotationRows(const TrackEvaluation& e, std::vector<MetricRow>* rows) {
  const MotionErrors* floor = e.floor ? &e.floor->errors : nullptr;
  rows->push_back({"joint rotation RMS", Fixed(e.joint_geodesic_stats.rms, 2),
                   "deg (geodesic" +
                       (floor ? "; floor " + Fixed(floor->joint_geodesic_stats.rms, 2) : "") +
                       ")"});
  rows->push_back(
      {"joint rotation max", Fixed(e.joint_geodesic_stats.max, 2),
       floor ? "deg (floor " + Fixed(floor->joint_geodesic_stats.max, 2) + ")" : "deg"});
  rows->push_back({"representable rotation RMS / max", RmsMax(e.joint_representable_stats),
                   "deg (hinge flexion, ball swing" +
                       (floor ? "; floor " + RmsMax(floor->joint_representable_stats) : "") + ")"});
  for (size_t i = 0; i < e.rotations.size(); ++i) {
    const JointRotationError& r = e.rotations[i];
    rows->push_back({"  " + r.role + " RMS / max", RmsMax(r.geodesic_stats),
                     "deg" + FloorRmsMax(e, i, &JointRotationError::geodesic_stats)});
    if (r.type == "hinge") {
      rows->push_back({"    flexion", RmsMax(r.flexion_stats),
                       "deg" + FloorRmsMax(e, i, &JointRotationError::flexion_stats)});
      rows->push_back({"    off-axis of the truth", RmsMax(r.off_axis_truth_stats),
                       "deg: what a hinge cannot reach"});
    } else if (r.type == "ball") {
      rows->push_back({"    swing", RmsMax(r.swing_stats),
                       "deg" + FloorRmsMax(e, i, &JointRotationError::swing_stats)});
      rows->push_back({"    twist", RmsMax(r.twist_stats),
                       "deg" + FloorRmsMax(e, i, &JointRotationError::twist_stats)});
    }
  }
}

std::string LostIntervalsText(const LimbLostResult& limb) {
  std::string text;
  for (const LostInterval& interval : limb.intervals) {
    if (!text.empty()) text += ", ";
    text += '[';
    text += std::to_string(interval.first_frame);
    text += '-';
    text += std::to_string(interval.last_frame);
    text += "] -> ";
    text += interval.recovery_frame ? std::to_string(*interval.recovery_frame) : "never";
  }
  return text.empty() ? "" : "intervals " + text;
}

void AddLostRows(const TrackEvaluation& e, std::vector<MetricRow>* rows) {
  const TrackEvaluationOptions& o = e.options;
  const char* rotation = o.lost_rotation_rule == LostRotationRule::kGeodesic
                             ? " or geodesic rotation > "
                             : " or hinge flexion / ball swing error > ";
  rows->push_back({"lost-limb rule", LostRotationRuleName(o.lost_rotation_rule),
                   "position > " + Fixed(o.lost_position_error_mm, 0) + " mm" + rotation +
                       Fixed(o.lost_rotation_error_deg, 0) + " deg, " +
                       std::to_string(o.lost_min_frames) + "+ frames"});
  for (size_t i = 0; i < e.limbs.size(); ++i) {
    const LimbLostResult& limb = e.limbs[i];
    std::string note = LostIntervalsText(limb);
    if (e.floor && i < e.floor->errors.limbs.size() &&
        e.floor->errors.limbs[i].num_lost_frames > 0) {
      note += (note.empty() ? "" : "; ") + std::string("the floor itself is lost ") +
              std::to_string(e.floor->errors.limbs[i].num_lost_frames) + " frames";
    }
    rows->push_back({limb.limb + " lost frames", std::to_string(limb.num_lost_frames), note});
  }
}

}  // namespace

std::vector<MetricRow> TrackEvaluationRows(const TrackEvaluation& e) {
  std::vector<MetricRow> rows;
  rows.push_back({"frames", std::to_string(e.frames.size()), ""});
  AddRotationRows(e, &rows);
  const MotionErrors* floor = e.floor ? &e.floor->errors : nullptr;
  rows.push_back({"torso pivot error mean", Fixed(e.torso_pivot_stats.mean_abs, 1), "mm"});
  rows.push_back({"MPJPE mean / median / max",
                  Fixed(e.mpjpe_stats.mean_abs, 1) + " / " + Fixed(e.mpjpe_stats.median_abs, 1) +
                      " / " + Fixed(e.mpjpe_stats.max, 1),
                  "mm (" + std::to_string(e.positions.size()) + " roles" +
                      (floor ? "; floor " + Fixed(floor->mpjpe_stats.mean_abs, 1) + " / " +
                                   Fixed(floor->mpjpe_stats.median_abs, 1) + " / " +
                                   Fixed(floor->mpjpe_stats.max, 1)
                             : "") +
                      ")"});
  rows.push_back({"PA-MPJPE mean / median / max",
                  Fixed(e.pa_mpjpe_stats.mean_abs, 1) + " / " +
                      Fixed(e.pa_mpjpe_stats.median_abs, 1) + " / " +
                      Fixed(e.pa_mpjpe_stats.max, 1),
                  "mm"});
  AddLostRows(e, &rows);
  if (e.floor) {
    const RepresentationFloorResult& f = *e.floor;
    rows.push_back({"floor fit per frame median / max",
                    Fixed(f.median_fit_ms, 2) + " / " + Fixed(f.max_fit_ms, 2),
                    "ms (" + std::to_string(f.num_not_converged) + " frames not converged)"});
  }
  const TrackTiming& t = e.timing;
  rows.push_back({"reinitialised / failed frames",
                  std::to_string(t.num_reinitialised) + " / " + std::to_string(t.num_failed), ""});
  rows.push_back({"median frame time", Fixed(t.median_total_ms, 1),
                  "ms (prepare " + Fixed(t.median_prepare_ms, 1) + ", SFS " +
                      Fixed(t.median_sfs_ms, 1) + ", align " + Fixed(t.median_align_ms, 1) + ")"});
  rows.push_back({"total tracking time", Fixed(t.total_s, 2), "s"});
  return rows;
}

}  // namespace sfsat
