#include "metrics/shape/shape_directory.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/geometry/rotation.h"
#include "core/io/csv_table.h"
#include "core/io/json_fields.h"
#include "core/io/output_folder.h"
#include "core/io/ply.h"
#include "core/io/text_file.h"

namespace sfsat {
namespace {

// The header of motions.csv (tracker/model/shape_output.h writes it).
constexpr const char* kMotionsHeader =
    "frame,aa_x_rad,aa_y_rad,aa_z_rad,t_x_m,t_y_m,t_z_m,direct_aa_x_rad,direct_aa_y_rad,"
    "direct_aa_z_rad,direct_t_x_m,direct_t_y_m,direct_t_z_m,initial_cost,final_cost,"
    "lm_iterations,outer_iterations,forward_visible,backward_visible,num_csps,num_points";

StatusOr<nlohmann::json> ReadJson(const std::string& path) {
  SFSAT_RETURN_IF_ERROR(CheckNotSpecialFile(path));
  std::ifstream in(path);
  if (!in) return Status::Error(path + ": cannot open");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return ParseJsonText(buffer.str(), path);
}

StatusOr<std::vector<ShapeMotionRow>> ReadMotions(const std::string& path) {
  SFSAT_ASSIGN_OR_RETURN(const CsvTable table, CsvTable::Open(path, kMotionsHeader));
  std::vector<ShapeMotionRow> rows;
  for (int r = 0; r < table.num_rows(); ++r) {
    SFSAT_ASSIGN_OR_RETURN(const std::vector<std::string> fields, table.Row(r));
    ShapeMotionRow row;
    SFSAT_ASSIGN_OR_RETURN(const long long frame, table.Integer(r, fields, 0, 0, 1 << 30));
    row.frame = static_cast<int>(frame);
    for (int which = 0; which < 2; ++which) {
      SFSAT_ASSIGN_OR_RETURN(const Eigen::Vector3d aa, table.Vector(r, fields, 1 + 6 * which));
      SFSAT_ASSIGN_OR_RETURN(const Eigen::Vector3d t, table.Vector(r, fields, 4 + 6 * which));
      const Rigid3d motion(QuaternionFromAngleAxis(aa), t);
      (which == 0 ? row.frame_from_reference : row.direct_frame_from_reference) = motion;
    }
    SFSAT_ASSIGN_OR_RETURN(row.final_cost, table.Number(r, fields, 14));
    SFSAT_ASSIGN_OR_RETURN(const long long iterations, table.Integer(r, fields, 15, 0, 1 << 30));
    row.lm_iterations = static_cast<int>(iterations);
    rows.push_back(row);
  }
  if (rows.size() < 2) return Status::Error(path + ": expected at least 2 frames");
  return rows;
}

// The grid of summary.json's `key` section and the occupied voxel centres of ply_path.
StatusOr<OccupancyGrid> ReadHull(const nlohmann::json& summary, const std::string& key,
                                 const std::string& summary_path, const std::string& ply_path) {
  const std::string where = summary_path + ": " + key;
  if (!summary.contains(key) || !summary[key].is_object()) {
    return Status::Error(where + ": missing");
  }
  const nlohmann::json& s = summary[key];
  OccupancyGrid grid;
  try {
    grid.geometry.voxel_size_m = s.at("voxel_size_m").get<double>();
    const std::vector<double> origin = s.at("grid_origin_m").get<std::vector<double>>();
    const std::vector<int> dims = s.at("grid_dims").get<std::vector<int>>();
    if (origin.size() != 3 || dims.size() != 3) {
      return Status::Error(where + ": grid_origin_m and grid_dims: expected 3 values each");
    }
    // summary.json gives the centre of voxel 0, metrics' grid its minimum corner.
    grid.geometry.origin_m = Eigen::Vector3d(origin[0], origin[1], origin[2]) -
                             Eigen::Vector3d::Constant(0.5 * grid.geometry.voxel_size_m);
    grid.geometry.dims = Eigen::Vector3i(dims[0], dims[1], dims[2]);
  } catch (const nlohmann::json::exception& e) {
    return Status::Error(where + ": expected voxel_size_m, grid_origin_m, grid_dims (" + e.what() +
                         ")");
  }
  SFSAT_RETURN_IF_ERROR(grid.geometry.Check().WithContext(where));
  SFSAT_ASSIGN_OR_RETURN(const PlyMesh ply, ReadPly(ply_path));
  grid.occupancy.assign(grid.geometry.num_voxels(), 0);
  for (int i = 0; i < ply.num_vertices(); ++i) {
    const Eigen::Vector3d p = ply.positions[i].cast<double>();
    const Eigen::Vector3i v = grid.geometry.VoxelOf(p);
    const Eigen::Vector3d off_centre = p - grid.geometry.Centre(v.x(), v.y(), v.z());
    if (!grid.geometry.Contains(v) ||
        off_centre.cwiseAbs().maxCoeff() > 0.01 * grid.geometry.voxel_size_m) {
      return Status::Error(ply_path + ": vertex " + std::to_string(i) +
                           " is not the centre of a voxel of the grid in " + summary_path);
    }
    grid.occupancy[grid.geometry.Index(v.x(), v.y(), v.z())] = 1;
  }
  return grid;
}

}  // namespace

StatusOr<ShapeDirectory> ReadShapeDirectory(const std::string& dir) {
  ShapeDirectory out;
  out.dir = dir;
  const std::string summary_path = dir + "/summary.json";
  SFSAT_ASSIGN_OR_RETURN(out.summary, ReadJson(summary_path));
  SFSAT_RETURN_IF_ERROR(CheckCompleteOutput(dir, "shape"));
  SFSAT_ASSIGN_OR_RETURN(out.config, ReadJson(dir + "/config.json"));
  if (out.summary.value("format", std::string()) != "sfsat-turntable-shape") {
    return Status::Error(summary_path +
                         ": format: expected \"sfsat-turntable-shape\" (is this the output of "
                         "sfsat model shape?)");
  }
  SFSAT_ASSIGN_OR_RETURN(out.motions, ReadMotions(dir + "/motions.csv"));
  SFSAT_ASSIGN_OR_RETURN(out.hull, ReadHull(out.summary, "hull", summary_path, dir + "/hull.ply"));
  if (out.summary.contains("hull_tolerant")) {
    SFSAT_ASSIGN_OR_RETURN(out.tolerant_hull, ReadHull(out.summary, "hull_tolerant", summary_path,
                                                       dir + "/hull_tolerant.ply"));
  }
  const std::string shape_path = dir + "/shape.ply";
  PlyReadOptions read;
  read.label_properties = {"num_views"};
  SFSAT_ASSIGN_OR_RETURN(const PlyMesh shape, ReadPly(shape_path, read));
  if (shape.num_vertices() == 0) return Status::Error(shape_path + ": no points");
  if (shape.colors.size() != shape.positions.size()) {
    return Status::Error(shape_path + ": expected colored points (red, green, blue)");
  }
  for (int i = 0; i < shape.num_vertices(); ++i) {
    out.surface_points_m.push_back(shape.positions[i].cast<double>());
    const auto& c = shape.colors[i];
    out.surface_colors_rgb.push_back(Eigen::Vector3d(c[0], c[1], c[2]) / 255.0);
    out.surface_num_views.push_back(shape.labels.empty() ? 1 : shape.labels[i]);
  }
  return out;
}

}  // namespace sfsat
