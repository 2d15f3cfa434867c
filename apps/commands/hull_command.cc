// sfsat hull SEQUENCE --frame N -o DIR: the visual hull, bounding edges and
// colored surface points of one frame (ALGORITHMS.md §1-2). Writes
//   hull_surface.ply  surface voxel centres, colored by the views that see them
//   csps.ply          colored surface points (label = generating camera)
//   summary.json      counts, timings and the effective options
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "apps/command_registry.h"
#include "apps/pipeline/hull_run_options.h"
#include "core/io/ply.h"
#include "core/sequence/sequence.h"
#include "tracker/sfs/frame_hull.h"

namespace sfsat {
namespace {

struct HullCommandOptions {
  std::string sequence;
  std::string output;
  int frame = 0;
  HullRunOptions sfs;
  bool ascii = false;
};

std::array<uint8_t, 3> ToRgb8(const Eigen::Vector3f& c) {
  auto q = [](float x) { return static_cast<uint8_t>(std::clamp(x, 0.0f, 1.0f) * 255.0f + 0.5f); };
  return {q(c.x()), q(c.y()), q(c.z())};
}

Status RunHull(const HullCommandOptions& o) {
  HullPipelineOptions options = ToHullPipelineOptions(o.sfs);
  SFSAT_RETURN_IF_ERROR(options.Check().WithContext("sfsat hull options"));

  std::cerr << "hull: opening " << o.sequence << "\n";
  SFSAT_ASSIGN_OR_RETURN(SequenceReader reader, SequenceReader::Open(o.sequence));
  std::cerr << "hull: frame " << o.frame << ", " << reader.calibration().size()
            << " cameras, voxel " << o.sfs.voxel_size_mm << " mm\n";
  SFSAT_ASSIGN_OR_RETURN(HullResult result, ComputeFrameHull(reader, o.frame, options));
  std::cerr << "hull: " << result.hull.num_occupied_voxels << " occupied voxels ("
            << result.hull.num_surface_voxels << " on the surface) in "
            << result.hull.total_time_s * 1e3 << " ms; " << result.edges.num_edges
            << " bounding edges in " << result.edges.total_time_s * 1e3 << " ms; "
            << result.csps.num_csps << " CSPs in " << result.csps.time_s * 1e3
            << " ms (visibility maps " << result.visibility_index_time_s * 1e3 << " ms)\n";

  std::error_code ec;
  std::filesystem::create_directories(o.output, ec);
  if (ec) return Status::Error(o.output + ": cannot create directory: " + ec.message());
  PlyWriteOptions ply_options;
  ply_options.binary = !o.ascii;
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
                     std::to_string(o.frame)};
    SFSAT_RETURN_IF_ERROR(WritePly(o.output + "/hull_surface.ply", mesh, opts));
  }
  {
    PlyMesh mesh;
    for (const ColoredSurfacePoint& c : result.csps.points) {
      mesh.positions.push_back(c.position_in_world.cast<float>());
      mesh.colors.push_back(ToRgb8(c.color_rgb));
      mesh.labels.push_back(c.camera);
    }
    PlyWriteOptions opts = ply_options;
    opts.comments = {"sfsat hull: colored surface points (metres, world, Z up), frame " +
                     std::to_string(o.frame) + "; camera = generating view index"};
    SFSAT_RETURN_IF_ERROR(WritePly(o.output + "/csps.ply", mesh, opts));
  }
  nlohmann::json summary = HullSummaryJson(result, options);
  summary["sequence"] = o.sequence;
  std::ofstream out(o.output + "/summary.json");
  out << summary.dump(2) << "\n";
  if (!out) return Status::Error(o.output + "/summary.json: cannot write");
  std::cerr << "hull: wrote " << o.output << "/{hull_surface.ply,csps.ply,summary.json}\n";
  return Status::Ok();
}

void SetUp(CLI::App& cmd, CommandAction* action) {
  auto o = std::make_shared<HullCommandOptions>();
  cmd.add_option("sequence", o->sequence, "Sequence directory")->required();
  cmd.add_option("-o,--output", o->output, "Output directory")->required();
  cmd.add_option("--frame", o->frame, "Frame index")->capture_default_str();
  AddHullRunOptions(cmd, &o->sfs);
  cmd.add_flag("--ascii", o->ascii, "Write ASCII PLY instead of binary");
  *action = [o]() { return RunHull(*o); };
}

}  // namespace
}  // namespace sfsat

SFSAT_REGISTER_COMMAND(hull, "Visual hull, bounding edges and CSPs of one frame", sfsat::SetUp);
