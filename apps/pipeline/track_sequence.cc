#include "apps/pipeline/track_sequence.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "apps/pipeline/track_outputs.h"
#include "core/model/articulated_model_io.h"
#include "core/sequence/sequence.h"
#include "tracker/track/sequence_tracker.h"

namespace sfsat {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

json YamlToJson(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: {
      json j = json::object();
      for (const auto& kv : node) j[kv.first.as<std::string>()] = YamlToJson(kv.second);
      return j;
    }
    case YAML::NodeType::Sequence: {
      json j = json::array();
      for (const auto& item : node) j.push_back(YamlToJson(item));
      return j;
    }
    case YAML::NodeType::Scalar: {
      const std::string text = node.Scalar();
      if (text == "true" || text == "false") return text == "true";
      const json parsed = json::parse(text, nullptr, /*allow_exceptions=*/false);
      if (!parsed.is_discarded() && parsed.is_number()) return parsed;
      return text;
    }
    default:
      return nullptr;
  }
}

StatusOr<std::vector<double>> ReadInitialState(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Status::Error(path + ": cannot open the initial state");
  std::string line;
  std::vector<std::string> rows;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty()) rows.push_back(line);
  }
  if (rows.empty()) return Status::Error(path + ": empty file, expected a state row");
  // A state.csv has a header starting with "frame"; take its first data row and
  // drop the frame column. Otherwise the file is one row of values.
  size_t row = 0;
  bool drop_first = false;
  if (rows[0].rfind("frame", 0) == 0) {
    if (rows.size() < 2) return Status::Error(path + ":2: expected a state row after the header");
    row = 1;
    drop_first = true;
  }
  std::vector<double> values;
  std::stringstream ss(rows[row]);
  std::string cell;
  int column = 0;
  while (std::getline(ss, cell, ',')) {
    ++column;
    if (drop_first && column == 1) continue;
    try {
      size_t used = 0;
      values.push_back(std::stod(cell, &used));
      if (used != cell.size()) throw std::invalid_argument(cell);
    } catch (const std::exception&) {
      return Status::Error(path + ":" + std::to_string(row + 1) + ":" + std::to_string(column) +
                           ": expected a number, got '" + cell + "'");
    }
  }
  return values;
}

}  // namespace

Status ApplySetting(const std::string& setting, json* j) {
  const size_t eq = setting.find('=');
  if (eq == std::string::npos || eq == 0) {
    return Status::Error("--set " + setting + ": expected key=value (e.g. alignment.tau=0.1)");
  }
  const std::string key = setting.substr(0, eq);
  const std::string text = setting.substr(eq + 1);
  json value = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (value.is_discarded()) value = text;
  json* node = j;
  std::stringstream ss(key);
  std::string part;
  std::vector<std::string> parts;
  while (std::getline(ss, part, '.')) parts.push_back(part);
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    if (parts[i].empty()) return Status::Error("--set " + setting + ": empty key part");
    if (!node->contains(parts[i]) || !(*node)[parts[i]].is_object()) {
      (*node)[parts[i]] = json::object();
    }
    node = &(*node)[parts[i]];
  }
  (*node)[parts.back()] = value;
  return Status::Ok();
}

StatusOr<json> ReadConfigFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Status::Error(path + ": cannot open the config file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const size_t first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text[first] == '{') {
    json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded()) return Status::Error(path + ": not valid JSON");
    return j;
  }
  try {
    const json j = YamlToJson(YAML::Load(text));
    if (!j.is_object()) return Status::Error(path + ": expected a mapping of option keys");
    return j;
  } catch (const YAML::Exception& e) {
    return Status::Error(path + ": YAML error at line " + std::to_string(e.mark.line + 1) + ": " +
                         e.msg);
  }
}

StatusOr<TrackResult> RunTrack(const TrackRunOptions& o) {
  json given = json::object();
  if (!o.config_file.empty()) {
    SFSAT_ASSIGN_OR_RETURN(given, ReadConfigFile(o.config_file));
  }
  given.merge_patch(o.overrides);
  for (const std::string& setting : o.settings) SFSAT_RETURN_IF_ERROR(ApplySetting(setting, &given));
  TrackerOptions options;
  SFSAT_RETURN_IF_ERROR(TrackerOptionsFromJson(given, &options)
                            .WithContext(o.config_file.empty() ? "options" : o.config_file));
  if (!o.init_file.empty()) {
    SFSAT_ASSIGN_OR_RETURN(options.initial_state, ReadInitialState(o.init_file));
  }

  SFSAT_ASSIGN_OR_RETURN(const ArticulatedModel model, ReadArticulatedModel(o.model));
  SFSAT_ASSIGN_OR_RETURN(const SequenceReader sequence, SequenceReader::Open(o.sequence));
  const int last = o.last_frame < 0 ? sequence.info().num_frames - 1 : o.last_frame;
  if (!o.quiet) {
    std::cerr << "track: model " << o.model << " (" << model.points.size() << " points, "
              << model.NumDof() << " DOF), sequence " << o.sequence << " frames " << o.first_frame
              << "-" << last << ", " << sequence.calibration().size() << " cameras\n";
  }
  SFSAT_ASSIGN_OR_RETURN(const SequenceTracker tracker, SequenceTracker::Create(model, options));
  if (!o.quiet) {
    std::cerr << "track: " << tracker.model().points.size() << " model points after thinning to "
              << options.model_point_spacing_m * 1e3 << " mm\n";
  }
  TrackProgress progress = nullptr;
  if (!o.quiet) {
    progress = [](int done, int total) {
      std::cerr << "\rtrack: frame " << done << "/" << total << std::flush;
      if (done == total) std::cerr << "\n";
    };
  }
  SFSAT_ASSIGN_OR_RETURN(TrackResult result, tracker.Track(sequence, o.first_frame, last, progress));
  result.model_dir = o.model;
  result.sequence_dir = o.sequence;

  std::error_code ec;
  fs::create_directories(o.output, ec);
  if (ec) return Status::Error(o.output + ": cannot create directory: " + ec.message());
  // Remove a previous run's completion mark first, so a failure below never
  // leaves an old "complete" track.json beside new files.
  fs::remove(fs::path(o.output) / "track.json", ec);
  SFSAT_RETURN_IF_ERROR(
      WriteTrackBvh((fs::path(o.output) / "motion.bvh").string(), tracker.model(), result,
                    sequence.info().fps));

  // Overlays.
  int camera = 0;
  if (!o.overlay_camera.empty()) {
    camera = -1;
    for (int k = 0; k < sequence.calibration().size(); ++k) {
      if (sequence.calibration().cameras[k].name == o.overlay_camera) camera = k;
    }
    if (camera < 0) {
      try {
        camera = std::stoi(o.overlay_camera);
      } catch (const std::exception&) {
        camera = -1;
      }
    }
    if (camera < 0 || camera >= sequence.calibration().size()) {
      return Status::Error("--overlay-camera " + o.overlay_camera + ": no such camera");
    }
  }
  std::vector<int> overlay_frames = o.overlay_frames;
  if (overlay_frames.empty()) overlay_frames = {o.first_frame, (o.first_frame + last) / 2, last};
  const std::string camera_name = sequence.calibration().cameras[camera].name;
  const fs::path overlay_dir = fs::path(o.output) / "overlays" / camera_name;
  fs::create_directories(overlay_dir, ec);
  for (const TrackFrameRecord& frame : result.frames) {
    if (std::find(overlay_frames.begin(), overlay_frames.end(), frame.frame) ==
        overlay_frames.end()) {
      continue;
    }
    SFSAT_ASSIGN_OR_RETURN(const cv::Mat image, sequence.ReadImage(camera, frame.frame));
    const cv::Mat overlay = DrawTrackOverlay(image, sequence.calibration().cameras[camera],
                                             tracker.model(), result, frame);
    char name[32];
    std::snprintf(name, sizeof(name), "%06d.png", frame.frame);
    const std::string path = (overlay_dir / name).string();
    if (!cv::imwrite(path, overlay)) return Status::Error(path + ": cannot write the overlay");
  }
  // The TrackResult files last: track.json with "complete" is the final write.
  SFSAT_RETURN_IF_ERROR(WriteTrackResult(o.output, result));
  return result;
}

}  // namespace sfsat
