#include "apps/pipeline/hull_frame.h"

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "apps/pipeline/hull_run_options.h"
#include "core/io/json_fields.h"
#include "core/io/output_folder.h"
#include "core/io/ply.h"
#include "core/io/text_file.h"
#include "core/sequence/sequence.h"

namespace sfsat {
namespace {

std::array<uint8_t, 3> ToRgb8(const Eigen::Vector3f& c) {
  auto q = [](float x) { return static_cast<uint8_t>(std::clamp(x, 0.0f, 1.0f) * 255.0f + 0.5f); };
  return {q(c.x()), q(c.y()), q(c.z())};
}

}  // namespace

Status WriteHullPlys(const std::string& dir, const HullResult& result, bool ascii) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Status::Error(dir + ": cannot create directory: " + ec.message());
  PlyWriteOptions ply_options;
  ply_options.binary = !ascii;
  ply_options.label_property = "camera";
  {
    PlyMesh mesh;
    for (size_t i = 0; i < result.hull.surface_voxels.size(); ++i) {
      mesh.positions.push_back(
          result.hull.grid.Center(result.hull.surface_voxels[i]).cast<float>());
      mesh.colors.push_back(ToRgb8(result.surface_voxel_colors[i]));
    }
    PlyWriteOptions opts = ply_options;
    opts.comments = {"sfsat hull: surface voxel centres (metres, world, Z up), frame " +
                     std::to_string(result.frame)};
    SFSAT_RETURN_IF_ERROR(WritePly(dir + "/hull_surface.ply", mesh, opts));
  }
  PlyMesh mesh;
  for (const ColoredSurfacePoint& c : result.csps.points) {
    mesh.positions.push_back(c.position_in_world.cast<float>());
    mesh.colors.push_back(ToRgb8(c.color_rgb));
    mesh.labels.push_back(c.camera);
  }
  PlyWriteOptions opts = ply_options;
  opts.comments = {"sfsat hull: colored surface points (metres, world, Z up), frame " +
                   std::to_string(result.frame) + "; camera = generating view index"};
  return WritePly(dir + "/csps.ply", mesh, opts);
}

Status RunHullFrame(const HullFrameRunOptions& o) {
  SFSAT_ASSIGN_OR_RETURN(const HullRunOptions run, HullRunOptionsFrom(o.options));
  const HullPipelineOptions options = ToHullPipelineOptions(run);

  const OutputFolderOptions output{
      .kind = "hull", .inputs = {o.sequence, o.options.config_file}, .force = o.force};
  SFSAT_RETURN_IF_ERROR(CheckOutputTarget(o.output, output));
  std::cerr << "hull: opening " << o.sequence << "\n";
  SFSAT_ASSIGN_OR_RETURN(SequenceReader reader, SequenceReader::Open(o.sequence));
  std::cerr << "hull: frame " << o.frame << ", " << reader.calibration().size()
            << " cameras, voxel " << options.hull.voxel_size_m * 1e3 << " mm\n";
  SFSAT_ASSIGN_OR_RETURN(HullResult result, ComputeFrameHull(reader, o.frame, options));
  std::cerr << "hull: " << result.hull.num_occupied_voxels << " occupied voxels ("
            << result.hull.num_surface_voxels << " on the surface) in "
            << result.hull.total_time_s * 1e3 << " ms; " << result.edges.num_edges
            << " bounding edges in " << result.edges.total_time_s * 1e3 << " ms; "
            << result.csps.num_csps << " CSPs in " << result.csps.time_s * 1e3
            << " ms (visibility maps " << result.visibility_index_time_s * 1e3 << " ms)\n";

  SFSAT_RETURN_IF_ERROR(CheckHullNotEmpty(result.hull)
                            .WithContext(o.sequence + ": frame " + std::to_string(o.frame)));
  SFSAT_ASSIGN_OR_RETURN(OutputFolder folder, OutputFolder::Prepare(o.output, output));
  SFSAT_RETURN_IF_ERROR(WriteHullPlys(folder.path(), result, o.ascii));
  nlohmann::json summary = HullSummaryJson(result, options);
  summary["sequence"] = o.sequence;
  SFSAT_RETURN_IF_ERROR(WriteTextFile(folder.path() + "/summary.json", JsonText(summary) + "\n"));
  SFSAT_RETURN_IF_ERROR(folder.Commit());
  std::cerr << "hull: wrote " << o.output << "/{hull_surface.ply,csps.ply,summary.json}\n";
  return Status::Ok();
}

}  // namespace sfsat
