#include "core/model/articulated_model_io.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>
#include <string>

#include "core/camera/calibration_io.h"
#include "core/image/image_io.h"
#include "core/io/json_fields.h"
#include "core/io/output_folder.h"
#include "core/io/text_file.h"
#include "core/model/model_points_ply.h"
#include "core/model/model_structure_json.h"

namespace sfsat {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json ModelToJson(const ArticulatedModel& model) {
  json j;
  j["format"] = kArticulatedModelFormatName;
  j["version"] = kArticulatedModelFormatVersion;
  ModelStructureJsonOptions structure;
  structure.num_dof = true;
  AddModelStructureJson(model, structure, &j);
  j["points"] = {{"file", "points.ply"}, {"count", model.points.size()}};
  json cameras = json::array();
  for (const Camera& camera : model.reference_cameras.cameras) cameras.push_back(camera.name);
  j["reference_cameras"] = cameras;
  j["provenance"] = model.provenance.is_null() ? json::object() : model.provenance;
  return j;
}

Status ParseModelJson(const std::string& file, const json& j, ArticulatedModel* model,
                      std::vector<std::string>* camera_names, long long* point_count) {
  const JsonFieldReader r(file);
  if (!j.is_object()) return Status::Error(file + ": expected a JSON object");
  SFSAT_RETURN_IF_ERROR(
      r.KnownKeys(j, "",
                  {"format", "version", "parts", "joints", "torso_pivot_m", "end_sites",
                   "dof_layout", "num_dof", "points", "reference_cameras", "provenance"}));
  std::string format;
  SFSAT_RETURN_IF_ERROR(r.String(j, "format", "format", &format));
  if (format != kArticulatedModelFormatName) {
    return r.Error("format",
                   std::string("\"") + kArticulatedModelFormatName + "\", got \"" + format + "\"");
  }
  int version = 0;
  SFSAT_RETURN_IF_ERROR(r.Int(j, "version", "version", &version));
  if (version != kArticulatedModelFormatVersion) {
    return r.Error("version", std::to_string(kArticulatedModelFormatVersion) + ", got " +
                                  std::to_string(version));
  }
  ModelStructureJsonOptions structure;
  structure.num_dof = true;
  SFSAT_RETURN_IF_ERROR(ParseModelStructureJson(r, j, structure, model));

  const json* points = nullptr;
  SFSAT_RETURN_IF_ERROR(r.Get(j, "points", "points", &points));
  SFSAT_RETURN_IF_ERROR(r.KnownKeys(*points, "points", {"file", "count"}));
  std::string points_file;
  SFSAT_RETURN_IF_ERROR(r.String(*points, "file", "points.file", &points_file));
  if (points_file != "points.ply") return r.Error("points.file", "\"points.ply\"");
  const json* count = nullptr;
  SFSAT_RETURN_IF_ERROR(r.Get(*points, "count", "points.count", &count));
  if (!count->is_number_unsigned() &&
      !(count->is_number_integer() && count->get<long long>() >= 0)) {
    return r.Error("points.count", "a non-negative integer");
  }
  *point_count = count->get<long long>();

  const json* cameras = nullptr;
  SFSAT_RETURN_IF_ERROR(r.Array(j, "reference_cameras", "reference_cameras", &cameras));
  std::set<std::string> unique;
  for (size_t i = 0; i < cameras->size(); ++i) {
    const json& c = (*cameras)[i];
    const std::string field = "reference_cameras[" + std::to_string(i) + "]";
    if (!c.is_string() || c.get<std::string>().empty()) return r.Error(field, "a camera name");
    const std::string name = c.get<std::string>();
    if (name.find('/') != std::string::npos || name.find("..") != std::string::npos) {
      return r.Error(field, "a camera name without '/' or '..'");
    }
    if (!unique.insert(name).second) return r.Error(field, "a unique camera name");
    camera_names->push_back(name);
  }
  if (j.contains("provenance")) model->provenance = j.at("provenance");
  return Status::Ok();
}

}  // namespace

Status WriteArticulatedModel(const std::string& dir, const ArticulatedModel& model) {
  const Status valid = model.Validate();
  if (!valid.ok()) return valid.WithContext("WriteArticulatedModel(" + dir + ")");
  std::error_code ec;
  // The folder reads as incomplete from here until the marker is written last.
  fs::remove(fs::path(dir) / kOutputMarkerFile, ec);
  fs::create_directories(fs::path(dir) / "images", ec);
  fs::create_directories(fs::path(dir) / "masks", ec);
  if (ec) return Status::Error(dir + ": cannot create directory: " + ec.message());

  const std::string json_path = (fs::path(dir) / "model.json").string();
  SFSAT_RETURN_IF_ERROR(WriteTextFile(json_path, JsonText(ModelToJson(model)) + "\n"));
  SFSAT_RETURN_IF_ERROR(WriteModelPointsPly((fs::path(dir) / "points.ply").string(), model.points));
  if (!model.reference_cameras.cameras.empty()) {
    SFSAT_RETURN_IF_ERROR(WriteEasyMocapCalibration((fs::path(dir) / "intri.yml").string(),
                                                    (fs::path(dir) / "extri.yml").string(),
                                                    model.reference_cameras));
  }
  for (size_t i = 0; i < model.reference_cameras.cameras.size(); ++i) {
    const std::string& name = model.reference_cameras.cameras[i].name;
    const std::string image_path = (fs::path(dir) / "images" / (name + ".png")).string();
    const std::string mask_path = (fs::path(dir) / "masks" / (name + ".png")).string();
    SFSAT_RETURN_IF_ERROR(WritePng(image_path, model.reference_images[i]));
    SFSAT_RETURN_IF_ERROR(WritePng(mask_path, model.reference_masks[i]));
  }
  return WriteOutputMarker(dir, "model");
}

StatusOr<ArticulatedModel> ReadArticulatedModel(const std::string& dir) {
  const std::string json_path = (fs::path(dir) / "model.json").string();
  SFSAT_RETURN_IF_ERROR(CheckNotSpecialFile(json_path));
  SFSAT_RETURN_IF_ERROR(CheckCompleteOutput(dir, "model"));
  std::ifstream in(json_path);
  if (!in) return Status::Error(json_path + ": cannot open (not a model directory?)");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  SFSAT_ASSIGN_OR_RETURN(const json j, ParseJsonText(text, json_path));
  ArticulatedModel model;
  std::vector<std::string> camera_names;
  long long point_count = 0;
  SFSAT_RETURN_IF_ERROR(ParseModelJson(json_path, j, &model, &camera_names, &point_count));

  const std::string ply_path = (fs::path(dir) / "points.ply").string();
  SFSAT_ASSIGN_OR_RETURN(model.points, ReadModelPointsPly(ply_path));
  if (static_cast<long long>(model.points.size()) != point_count) {
    return Status::Error(json_path + ": field 'points.count': expected the number of points in " +
                         ply_path + " (" + std::to_string(model.points.size()) + "), got " +
                         std::to_string(point_count));
  }
  std::set<int> part_ids;
  for (const ModelPart& part : model.parts) part_ids.insert(part.id);
  for (size_t i = 0; i < model.points.size(); ++i) {
    if (part_ids.count(model.points[i].part_id) == 0) {
      return Status::Error(ply_path + ": vertex " + std::to_string(i) +
                           ": property 'part': " + std::to_string(model.points[i].part_id) +
                           " is not a part id of model.json");
    }
  }

  const std::string intri_path = (fs::path(dir) / "intri.yml").string();
  const std::string extri_path = (fs::path(dir) / "extri.yml").string();
  if (camera_names.empty()) {
    // A model without reference views (forward-only tracking) needs no calibration.
  } else {
    SFSAT_ASSIGN_OR_RETURN(CameraRig rig, ReadEasyMocapCalibration(intri_path, extri_path));
    for (const std::string& name : camera_names) {
      const int index = rig.FindCamera(name);
      if (index < 0) {
        return Status::Error(json_path + ": field 'reference_cameras': camera '" + name +
                             "' is not in " + intri_path);
      }
      model.reference_cameras.cameras.push_back(rig.cameras[index]);
    }
  }
  for (const Camera& camera : model.reference_cameras.cameras) {
    const cv::Size size(camera.intrinsics.width, camera.intrinsics.height);
    const std::string image_path = (fs::path(dir) / "images" / (camera.name + ".png")).string();
    const std::string mask_path = (fs::path(dir) / "masks" / (camera.name + ".png")).string();
    cv::Mat image = cv::imread(image_path, cv::IMREAD_COLOR);
    if (image.empty()) return Status::Error(image_path + ": cannot read PNG");
    if (image.size() != size) {
      return Status::Error(image_path + ": expected " + std::to_string(size.width) + "x" +
                           std::to_string(size.height) + " pixels (from " + intri_path + "), got " +
                           std::to_string(image.cols) + "x" + std::to_string(image.rows));
    }
    cv::Mat mask = cv::imread(mask_path, cv::IMREAD_UNCHANGED);
    if (mask.empty()) return Status::Error(mask_path + ": cannot read PNG");
    if (mask.type() != CV_8UC1 || mask.size() != size) {
      return Status::Error(mask_path + ": expected an 8-bit single-channel " +
                           std::to_string(size.width) + "x" + std::to_string(size.height) +
                           " mask");
    }
    for (int y = 0; y < mask.rows; ++y) {
      const uint8_t* row = mask.ptr<uint8_t>(y);
      for (int x = 0; x < mask.cols; ++x) {
        if (row[x] != 0 && row[x] != 255) {
          return Status::Error(mask_path + ": expected values 0 or 255, got " +
                               std::to_string(row[x]) + " at pixel (" + std::to_string(x) + ", " +
                               std::to_string(y) + ")");
        }
      }
    }
    model.reference_images.push_back(image);
    model.reference_masks.push_back(mask);
  }
  const Status valid = model.Validate();
  if (!valid.ok()) return valid.WithContext(dir);
  return model;
}

}  // namespace sfsat
