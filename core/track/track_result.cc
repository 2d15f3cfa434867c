#include "core/track/track_result.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "core/io/csv_table.h"
#include "core/io/json_fields.h"
#include "core/io/text_file.h"
#include "core/model/model_structure_json.h"

namespace sfsat {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kPartMotionsHeader = "frame,part,qw,qx,qy,qz,tx_m,ty_m,tz_m";
constexpr const char* kJointPositionsHeader = "frame,role,x_m,y_m,z_m";
constexpr const char* kFramesHeader =
    "frame,status,initial_cost,final_cost,lm_iterations,outer_iterations,num_csps,"
    "num_forward_residuals,num_backward_residuals,collisions,prepare_ms,sfs_ms,align_ms,total_ms";
constexpr long long kMaxFrame = 1LL << 30;
constexpr long long kMaxCount = (1LL << 31) - 1;

// The structure as an ArticulatedModel, to reuse its validation.
ArticulatedModel StructureOf(const TrackResult& result) {
  ArticulatedModel model;
  model.parts = result.parts;
  model.joints = result.joints;
  model.end_sites = result.end_sites;
  model.torso_pivot_in_reference_m = result.torso_pivot_in_reference_m;
  return model;
}

bool SameLayout(const std::vector<DofBlock>& a, const std::vector<DofBlock>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].name != b[i].name || a[i].offset != b[i].offset || a[i].size != b[i].size) {
      return false;
    }
  }
  return true;
}

bool IsUnit(const Eigen::Quaterniond& q) {
  return q.coeffs().allFinite() && std::abs(q.norm() - 1.0) <= 1e-6;
}

StatusOr<TrackFrameStatus> ParseStatus(const std::string& name) {
  for (TrackFrameStatus s :
       {TrackFrameStatus::kOk, TrackFrameStatus::kReinitialised, TrackFrameStatus::kFailed}) {
    if (name == TrackFrameStatusName(s)) return s;
  }
  return Status::Error("expected 'ok', 'reinitialised' or 'failed', got '" + name + "'");
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0;
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  double m = values[mid];
  if (values.size() % 2 == 0) {
    m = 0.5 * (m + *std::max_element(values.begin(), values.begin() + mid));
  }
  return m;
}

Status CheckForWriting(const TrackResult& result) {
  SFSAT_RETURN_IF_ERROR(StructureOf(result).Validate());
  if (!SameLayout(result.dof_layout, StructureOf(result).DofLayout())) {
    return Status::Error(
        "dof_layout: does not match the joints (expected the layout of "
        "ArticulatedModel::DofLayout())");
  }
  for (const ModelPart& part : result.parts) {
    if (!IsCsvSafe(part.name)) {
      return Status::Error("part name '" + part.name + "' contains a comma, quote or newline");
    }
  }
  for (const std::string& role : result.PositionRoles()) {
    if (!IsCsvSafe(role)) {
      return Status::Error("role '" + role + "' contains a comma, quote or newline");
    }
  }
  if (result.frames.empty()) return Status::Error("frames: expected at least one tracked frame");
  const size_t num_dof = result.NumDof();
  const size_t num_positions = result.PositionRoles().size();
  for (size_t i = 0; i < result.frames.size(); ++i) {
    const TrackFrameRecord& f = result.frames[i];
    const std::string where =
        "frames[" + std::to_string(i) + "] (frame " + std::to_string(f.frame) + ")";
    if (f.frame < 0 || f.frame > kMaxFrame) {
      return Status::Error(where + ": frame number out of range");
    }
    if (i > 0 && f.frame <= result.frames[i - 1].frame) {
      return Status::Error(where + ": frame numbers must increase");
    }
    if (f.state.size() != num_dof) {
      return Status::Error(where + ": state has " + std::to_string(f.state.size()) +
                           " values, the DOF layout " + std::to_string(num_dof));
    }
    for (double v : f.state) {
      if (!std::isfinite(v)) return Status::Error(where + ": state is not finite");
    }
    if (f.part_motions.size() != result.parts.size()) {
      return Status::Error(where + ": " + std::to_string(f.part_motions.size()) +
                           " part motions for " + std::to_string(result.parts.size()) + " parts");
    }
    for (const Rigid3d& m : f.part_motions) {
      if (!IsUnit(m.rotation) || !m.translation.allFinite()) {
        return Status::Error(where +
                             ": part motion is not a finite rigid motion (unit "
                             "quaternion, finite translation)");
      }
    }
    if (f.joint_positions.size() != num_positions) {
      return Status::Error(where + ": " + std::to_string(f.joint_positions.size()) +
                           " joint positions for " + std::to_string(num_positions) +
                           " position roles (joints, then end sites)");
    }
    for (const Eigen::Vector3d& p : f.joint_positions) {
      if (!p.allFinite()) return Status::Error(where + ": joint position is not finite");
    }
    for (const std::string& c : f.collisions) {
      if (c.empty() || !IsCsvSafe(c) || c.find(';') != std::string::npos) {
        return Status::Error(where + ": collision '" + c +
                             "' must be non-empty without ',', ';', quotes or newlines");
      }
    }
    const double numbers[] = {f.initial_cost, f.final_cost, f.prepare_ms,
                              f.sfs_ms,       f.align_ms,   f.total_ms};
    for (double v : numbers) {
      if (!std::isfinite(v)) return Status::Error(where + ": costs and times must be finite");
    }
    const int counts[] = {f.lm_iterations, f.outer_iterations, f.num_csps, f.num_forward_residuals,
                          f.num_backward_residuals};
    for (int v : counts) {
      if (v < 0) return Status::Error(where + ": counts must be non-negative");
    }
  }
  return Status::Ok();
}

json TrackJson(const TrackResult& result, bool complete) {
  json j;
  j["format"] = kTrackFormatName;
  j["version"] = kTrackFormatVersion;
  j["complete"] = complete;
  j["model"] = result.model_dir;
  j["sequence"] = result.sequence_dir;
  j["frames"] = json::array({result.frames.front().frame, result.frames.back().frame});
  ModelStructureJsonOptions structure;
  structure.joint_parent_part = true;
  AddModelStructureJson(StructureOf(result), structure, &j);
  j["model_provenance"] =
      result.model_provenance.is_null() ? json::object() : result.model_provenance;
  int num_reinitialised = 0, num_failed = 0;
  double total_ms = 0;
  std::vector<double> frame_ms;
  for (const TrackFrameRecord& f : result.frames) {
    num_reinitialised += f.status == TrackFrameStatus::kReinitialised;
    num_failed += f.status == TrackFrameStatus::kFailed;
    total_ms += f.total_ms;
    frame_ms.push_back(f.total_ms);
  }
  j["summary"] = {{"num_frames", result.frames.size()},
                  {"num_reinitialised", num_reinitialised},
                  {"num_failed", num_failed},
                  {"median_frame_ms", Median(frame_ms)},
                  {"total_s", total_ms / 1000.0}};
  return j;
}

std::string Join(const std::vector<std::string>& items, char separator) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += separator;
    out += items[i];
  }
  return out;
}

std::string Header(const std::vector<std::string>& columns) {
  return "frame," + Join(columns, ',');
}

}  // namespace

const char* TrackFrameStatusName(TrackFrameStatus status) {
  switch (status) {
    case TrackFrameStatus::kOk:
      return "ok";
    case TrackFrameStatus::kReinitialised:
      return "reinitialised";
    case TrackFrameStatus::kFailed:
      return "failed";
  }
  return "?";
}

std::vector<std::string> TrackResult::PositionRoles() const {
  std::vector<std::string> roles;
  for (const ModelJoint& joint : joints) roles.push_back(joint.role);
  for (const ModelEndSite& site : end_sites) roles.push_back(site.role);
  return roles;
}

std::vector<std::string> TrackResult::StateColumnNames() const {
  std::vector<std::string> names;
  for (size_t b = 0; b < dof_layout.size(); ++b) {
    const DofBlock& block = dof_layout[b];
    if (b == 0) {
      for (const char* suffix :
           {"_aa_x_rad", "_aa_y_rad", "_aa_z_rad", "_t_x_m", "_t_y_m", "_t_z_m"}) {
        names.push_back(block.name + suffix);
      }
    } else if (block.size == 3) {
      for (const char* suffix : {"_aa_x_rad", "_aa_y_rad", "_aa_z_rad"}) {
        names.push_back(block.name + suffix);
      }
    } else {
      names.push_back(block.name + "_angle_rad");
    }
  }
  return names;
}

int TrackResult::NumDof() const {
  int n = 0;
  for (const DofBlock& block : dof_layout) n += block.size;
  return n;
}

int TrackResult::FindPart(int part_id) const {
  for (size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].id == part_id) return static_cast<int>(i);
  }
  return -1;
}

int TrackResult::FindJoint(const std::string& role) const {
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].role == role) return static_cast<int>(i);
  }
  return -1;
}

int TrackResult::FindPositionRole(const std::string& role) const {
  const std::vector<std::string> roles = PositionRoles();
  const auto it = std::find(roles.begin(), roles.end(), role);
  return it == roles.end() ? -1 : static_cast<int>(it - roles.begin());
}

TrackResult TrackResultForModel(const ArticulatedModel& model, const std::string& model_dir,
                                const std::string& sequence_dir) {
  TrackResult result;
  result.model_dir = model_dir;
  result.sequence_dir = sequence_dir;
  result.parts = model.parts;
  result.joints = model.joints;
  result.end_sites = model.end_sites;
  result.dof_layout = model.DofLayout();
  result.torso_pivot_in_reference_m = model.torso_pivot_in_reference_m;
  result.model_provenance = model.provenance;
  return result;
}

Status WriteTrackResult(const std::string& dir, const TrackResult& result) {
  SFSAT_RETURN_IF_ERROR(CheckForWriting(result).WithContext("WriteTrackResult(" + dir + ")"));
  const fs::path root(dir);
  std::error_code ec;
  fs::create_directories(root, ec);
  if (ec) return Status::Error(dir + ": cannot create directory: " + ec.message());
  // Whatever was here before is no longer complete.
  fs::remove(root / "track.json", ec);
  if (ec) return Status::Error((root / "track.json").string() + ": cannot remove: " + ec.message());

  const json options = result.options.is_null() ? json::object() : result.options;
  SFSAT_RETURN_IF_ERROR(WriteTextFile((root / "config.json").string(), JsonText(options) + "\n"));

  std::ostringstream state, motions, positions, frames;
  state << Header(result.StateColumnNames()) << "\n";
  motions << kPartMotionsHeader << "\n";
  positions << kJointPositionsHeader << "\n";
  frames << kFramesHeader << "\n";
  const std::vector<std::string> roles = result.PositionRoles();
  for (const TrackFrameRecord& f : result.frames) {
    state << f.frame;
    for (double v : f.state) state << ',' << FormatShortest(v);
    state << "\n";
    for (size_t p = 0; p < result.parts.size(); ++p) {
      const Rigid3d& m = f.part_motions[p];
      motions << f.frame << ',' << result.parts[p].name << ',' << FormatShortest(m.rotation.w())
              << ',' << FormatShortest(m.rotation.x()) << ',' << FormatShortest(m.rotation.y())
              << ',' << FormatShortest(m.rotation.z()) << ',' << FormatShortest(m.translation.x())
              << ',' << FormatShortest(m.translation.y()) << ','
              << FormatShortest(m.translation.z()) << "\n";
    }
    for (size_t k = 0; k < roles.size(); ++k) {
      const Eigen::Vector3d& x = f.joint_positions[k];
      positions << f.frame << ',' << roles[k] << ',' << FormatShortest(x.x()) << ','
                << FormatShortest(x.y()) << ',' << FormatShortest(x.z()) << "\n";
    }
    frames << f.frame << ',' << TrackFrameStatusName(f.status) << ','
           << FormatShortest(f.initial_cost) << ',' << FormatShortest(f.final_cost) << ','
           << f.lm_iterations << ',' << f.outer_iterations << ',' << f.num_csps << ','
           << f.num_forward_residuals << ',' << f.num_backward_residuals << ','
           << Join(f.collisions, ';') << ',' << FormatShortest(f.prepare_ms) << ','
           << FormatShortest(f.sfs_ms) << ',' << FormatShortest(f.align_ms) << ','
           << FormatShortest(f.total_ms) << "\n";
  }
  SFSAT_RETURN_IF_ERROR(WriteTextFile((root / "state.csv").string(), state.str()));
  SFSAT_RETURN_IF_ERROR(WriteTextFile((root / "part_motions.csv").string(), motions.str()));
  SFSAT_RETURN_IF_ERROR(WriteTextFile((root / "joint_positions.csv").string(), positions.str()));
  SFSAT_RETURN_IF_ERROR(WriteTextFile((root / "frames.csv").string(), frames.str()));

  // Last, and atomically: a reader sees either no track.json or a complete one.
  const fs::path tmp = root / "track.json.tmp";
  SFSAT_RETURN_IF_ERROR(WriteTextFile(tmp.string(), JsonText(TrackJson(result, true)) + "\n"));
  fs::rename(tmp, root / "track.json", ec);
  if (ec) return Status::Error((root / "track.json").string() + ": cannot write: " + ec.message());
  return Status::Ok();
}

namespace {

struct TrackJsonSummary {
  int num_frames = 0;
  int num_reinitialised = 0;
  int num_failed = 0;
};

Status ParseTrackJson(const std::string& path, const json& j, TrackResult* result,
                      int frame_range[2], TrackJsonSummary* summary) {
  const JsonFieldReader r(path);
  if (!j.is_object()) return Status::Error(path + ": expected a JSON object");
  SFSAT_RETURN_IF_ERROR(r.KnownKeys(
      j, "",
      {"format", "version", "complete", "model", "sequence", "frames", "parts", "joints",
       "torso_pivot_m", "end_sites", "dof_layout", "model_provenance", "summary"}));
  std::string format;
  SFSAT_RETURN_IF_ERROR(r.String(j, "format", "format", &format));
  if (format != kTrackFormatName) {
    return r.Error("format", std::string("\"") + kTrackFormatName + "\", got \"" + format + "\"");
  }
  int version = 0;
  SFSAT_RETURN_IF_ERROR(r.Int(j, "version", "version", &version));
  if (version != kTrackFormatVersion) {
    return r.Error("version",
                   std::to_string(kTrackFormatVersion) + ", got " + std::to_string(version));
  }
  if (!j.contains("complete") || j["complete"] != true) {
    return r.Error("complete",
                   "true (the directory is incomplete: the tracker did not finish writing it)");
  }
  SFSAT_RETURN_IF_ERROR(r.String(j, "model", "model", &result->model_dir));
  SFSAT_RETURN_IF_ERROR(r.String(j, "sequence", "sequence", &result->sequence_dir));
  const json* frames = nullptr;
  SFSAT_RETURN_IF_ERROR(r.Array(j, "frames", "frames", &frames));
  if (frames->size() != 2 || !(*frames)[0].is_number_integer() ||
      !(*frames)[1].is_number_integer() || (*frames)[0].get<long long>() < 0 ||
      (*frames)[1].get<long long>() < (*frames)[0].get<long long>() ||
      (*frames)[1].get<long long>() > kMaxFrame) {
    return r.Error("frames", "[first, last] frame numbers with 0 <= first <= last");
  }
  frame_range[0] = (*frames)[0].get<int>();
  frame_range[1] = (*frames)[1].get<int>();

  ModelStructureJsonOptions options;
  options.joint_parent_part = true;
  ArticulatedModel structure;
  SFSAT_RETURN_IF_ERROR(ParseModelStructureJson(r, j, options, &structure));
  result->parts = structure.parts;
  result->joints = structure.joints;
  result->end_sites = structure.end_sites;
  result->torso_pivot_in_reference_m = structure.torso_pivot_in_reference_m;
  result->dof_layout = structure.DofLayout();
  const json* provenance = nullptr;
  SFSAT_RETURN_IF_ERROR(r.Object(j, "model_provenance", "model_provenance", &provenance));
  result->model_provenance = *provenance;
  const json* s = nullptr;
  SFSAT_RETURN_IF_ERROR(r.Object(j, "summary", "summary", &s));
  SFSAT_RETURN_IF_ERROR(r.Int(*s, "num_frames", "summary.num_frames", &summary->num_frames));
  SFSAT_RETURN_IF_ERROR(
      r.Int(*s, "num_reinitialised", "summary.num_reinitialised", &summary->num_reinitialised));
  SFSAT_RETURN_IF_ERROR(r.Int(*s, "num_failed", "summary.num_failed", &summary->num_failed));
  if (summary->num_frames < 1 || summary->num_frames > frame_range[1] - frame_range[0] + 1) {
    return r.Error("summary.num_frames", "between 1 and the length of 'frames' (" +
                                             std::to_string(frame_range[1] - frame_range[0] + 1) +
                                             "), got " + std::to_string(summary->num_frames));
  }
  return Status::Ok();
}

// state.csv: one row per tracked frame, frames ascending from frame_range[0]
// to frame_range[1]; fills frame and state of num_frames records.
Status ReadStateCsv(const fs::path& root, const int frame_range[2], int num_frames,
                    TrackResult* result) {
  const int num_dof = result->NumDof();
  SFSAT_ASSIGN_OR_RETURN(const CsvTable state, CsvTable::Open((root / "state.csv").string(),
                                                              Header(result->StateColumnNames())));
  if (state.num_rows() != num_frames) {
    return Status::Error(state.path() + ": expected " + std::to_string(num_frames) +
                         " rows (summary.num_frames of track.json), got " +
                         std::to_string(state.num_rows()));
  }
  result->frames.resize(num_frames);
  for (int r = 0; r < num_frames; ++r) {
    SFSAT_ASSIGN_OR_RETURN(const std::vector<std::string> row, state.Row(r));
    SFSAT_ASSIGN_OR_RETURN(const long long frame, state.Integer(r, row, 0, 0, kMaxFrame));
    TrackFrameRecord& record = result->frames[r];
    record.frame = static_cast<int>(frame);
    if (r == 0 && record.frame != frame_range[0]) {
      return Status::Error(state.Where(r, 0) +
                           ": expected the first frame of track.json's "
                           "'frames' (" +
                           std::to_string(frame_range[0]) + "), got " + row[0]);
    }
    if (r > 0 && record.frame <= result->frames[r - 1].frame) {
      return Status::Error(state.Where(r, 0) + ": expected a frame after " +
                           std::to_string(result->frames[r - 1].frame) +
                           " (rows are ordered by frame), got " + row[0]);
    }
    if (r == num_frames - 1 && record.frame != frame_range[1]) {
      return Status::Error(state.Where(r, 0) +
                           ": expected the last frame of track.json's "
                           "'frames' (" +
                           std::to_string(frame_range[1]) + "), got " + row[0]);
    }
    record.state.resize(num_dof);
    for (int k = 0; k < num_dof; ++k) {
      SFSAT_ASSIGN_OR_RETURN(record.state[k], state.Number(r, row, 1 + k));
    }
  }
  return Status::Ok();
}

// part_motions.csv: one row per frame and part, parts in the track's order.
Status ReadPartMotionsCsv(const fs::path& root, TrackResult* result) {
  const int num_frames = static_cast<int>(result->frames.size());
  const int num_parts = static_cast<int>(result->parts.size());
  SFSAT_ASSIGN_OR_RETURN(const CsvTable motions,
                         CsvTable::Open((root / "part_motions.csv").string(), kPartMotionsHeader));
  if (motions.num_rows() != num_frames * num_parts) {
    return Status::Error(motions.path() + ": expected " + std::to_string(num_frames * num_parts) +
                         " rows (" + std::to_string(num_frames) + " frames x " +
                         std::to_string(num_parts) + " parts), got " +
                         std::to_string(motions.num_rows()));
  }
  for (int r = 0; r < motions.num_rows(); ++r) {
    const int f = r / num_parts, p = r % num_parts;
    SFSAT_ASSIGN_OR_RETURN(const std::vector<std::string> row, motions.Row(r));
    SFSAT_RETURN_IF_ERROR(motions.Expect(r, row, 0, std::to_string(result->frames[f].frame)));
    SFSAT_RETURN_IF_ERROR(motions.Expect(r, row, 1, result->parts[p].name));
    Rigid3d m;
    SFSAT_ASSIGN_OR_RETURN(m.rotation, motions.Quaternion(r, row, 2));
    SFSAT_ASSIGN_OR_RETURN(m.translation, motions.Vector(r, row, 6));
    result->frames[f].part_motions.push_back(m);
  }
  return Status::Ok();
}

// joint_positions.csv: one row per frame and position role (PositionRoles()).
Status ReadJointPositionsCsv(const fs::path& root, TrackResult* result) {
  const int num_frames = static_cast<int>(result->frames.size());
  const std::vector<std::string> roles = result->PositionRoles();
  const int num_roles = static_cast<int>(roles.size());
  SFSAT_ASSIGN_OR_RETURN(
      const CsvTable positions,
      CsvTable::Open((root / "joint_positions.csv").string(), kJointPositionsHeader));
  if (positions.num_rows() != num_frames * num_roles) {
    return Status::Error(positions.path() + ": expected " + std::to_string(num_frames * num_roles) +
                         " rows (" + std::to_string(num_frames) + " frames x " +
                         std::to_string(num_roles) + " joints and end sites), got " +
                         std::to_string(positions.num_rows()));
  }
  for (int r = 0; r < positions.num_rows(); ++r) {
    const int f = r / num_roles, k = r % num_roles;
    SFSAT_ASSIGN_OR_RETURN(const std::vector<std::string> row, positions.Row(r));
    SFSAT_RETURN_IF_ERROR(positions.Expect(r, row, 0, std::to_string(result->frames[f].frame)));
    SFSAT_RETURN_IF_ERROR(positions.Expect(r, row, 1, roles[k]));
    SFSAT_ASSIGN_OR_RETURN(const Eigen::Vector3d x, positions.Vector(r, row, 2));
    result->frames[f].joint_positions.push_back(x);
  }
  return Status::Ok();
}

// The collisions column of frames.csv: ';'-separated part pairs, none empty.
Status ParseCollisions(const CsvTable& frames, int r, const std::string& cell,
                       std::vector<std::string>* collisions) {
  if (cell.empty()) return Status::Ok();
  size_t start = 0;
  while (true) {
    const size_t semicolon = cell.find(';', start);
    const std::string pair =
        cell.substr(start, semicolon == std::string::npos ? std::string::npos : semicolon - start);
    if (pair.empty()) {
      return Status::Error(frames.Where(r, 9) +
                           ": expected ';'-separated part pairs without empty items, got '" + cell +
                           "'");
    }
    collisions->push_back(pair);
    if (semicolon == std::string::npos) break;
    start = semicolon + 1;
  }
  return Status::Ok();
}

// frames.csv: status, costs, counts, collisions and times per frame; the
// status counts must agree with track.json's summary.
Status ReadFramesCsv(const fs::path& root, const std::string& json_path,
                     const TrackJsonSummary& summary, TrackResult* result) {
  const int num_frames = static_cast<int>(result->frames.size());
  SFSAT_ASSIGN_OR_RETURN(const CsvTable frames,
                         CsvTable::Open((root / "frames.csv").string(), kFramesHeader));
  if (frames.num_rows() != num_frames) {
    return Status::Error(frames.path() + ": expected " + std::to_string(num_frames) +
                         " rows (summary.num_frames of track.json), got " +
                         std::to_string(frames.num_rows()));
  }
  int num_reinitialised = 0, num_failed = 0;
  for (int r = 0; r < num_frames; ++r) {
    TrackFrameRecord& f = result->frames[r];
    SFSAT_ASSIGN_OR_RETURN(const std::vector<std::string> row, frames.Row(r));
    SFSAT_RETURN_IF_ERROR(frames.Expect(r, row, 0, std::to_string(f.frame)));
    const StatusOr<TrackFrameStatus> status = ParseStatus(row[1]);
    if (!status.ok()) return Status::Error(frames.Where(r, 1) + ": " + status.message());
    f.status = *status;
    num_reinitialised += f.status == TrackFrameStatus::kReinitialised;
    num_failed += f.status == TrackFrameStatus::kFailed;
    SFSAT_ASSIGN_OR_RETURN(f.initial_cost, frames.Number(r, row, 2));
    SFSAT_ASSIGN_OR_RETURN(f.final_cost, frames.Number(r, row, 3));
    int* counts[] = {&f.lm_iterations, &f.outer_iterations, &f.num_csps, &f.num_forward_residuals,
                     &f.num_backward_residuals};
    for (int k = 0; k < 5; ++k) {
      SFSAT_ASSIGN_OR_RETURN(const long long v, frames.Integer(r, row, 4 + k, 0, kMaxCount));
      *counts[k] = static_cast<int>(v);
    }
    SFSAT_RETURN_IF_ERROR(ParseCollisions(frames, r, row[9], &f.collisions));
    double* times[] = {&f.prepare_ms, &f.sfs_ms, &f.align_ms, &f.total_ms};
    for (int k = 0; k < 4; ++k) {
      SFSAT_ASSIGN_OR_RETURN(*times[k], frames.Number(r, row, 10 + k));
    }
  }
  if (num_reinitialised != summary.num_reinitialised || num_failed != summary.num_failed) {
    return Status::Error(json_path + ": field 'summary': expected num_reinitialised " +
                         std::to_string(num_reinitialised) + " and num_failed " +
                         std::to_string(num_failed) + " (counted in " + frames.path() + "), got " +
                         std::to_string(summary.num_reinitialised) + " and " +
                         std::to_string(summary.num_failed));
  }
  return Status::Ok();
}

}  // namespace

StatusOr<TrackResult> ReadTrackResult(const std::string& dir) {
  const fs::path root(dir);
  const std::string json_path = (root / "track.json").string();
  SFSAT_RETURN_IF_ERROR(CheckNotSpecialFile(json_path));
  if (!IsRegularFile(json_path)) {
    return Status::Error(json_path +
                         ": missing (not a track output directory, or the tracker has not "
                         "finished writing it)");
  }
  SFSAT_ASSIGN_OR_RETURN(const json j, ReadJsonFile(json_path));
  TrackResult result;
  int frame_range[2] = {0, 0};
  TrackJsonSummary summary;
  SFSAT_RETURN_IF_ERROR(ParseTrackJson(json_path, j, &result, frame_range, &summary));

  const std::string config_path = (root / "config.json").string();
  SFSAT_ASSIGN_OR_RETURN(result.options, ReadJsonFile(config_path));
  if (!result.options.is_object()) return Status::Error(config_path + ": expected a JSON object");

  SFSAT_RETURN_IF_ERROR(ReadStateCsv(root, frame_range, summary.num_frames, &result));
  SFSAT_RETURN_IF_ERROR(ReadPartMotionsCsv(root, &result));
  SFSAT_RETURN_IF_ERROR(ReadJointPositionsCsv(root, &result));
  SFSAT_RETURN_IF_ERROR(ReadFramesCsv(root, json_path, summary, &result));
  return result;
}

}  // namespace sfsat
