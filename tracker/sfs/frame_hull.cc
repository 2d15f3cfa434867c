#include "tracker/sfs/frame_hull.h"

#include <chrono>
#include <optional>
#include <string>

#include "core/io/option_fields.h"

namespace sfsat {
namespace {

using Clock = std::chrono::steady_clock;
double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

HullPipelineOptions HullPipelineOptions::AtResolution(double voxel_size_m, int boundary_step_px) {
  HullPipelineOptions options;
  options.hull.voxel_size_m = voxel_size_m;
  options.edges.boundary_step_px = boundary_step_px;
  return options;
}

Status HullPipelineOptions::Check() const {
  SFSAT_RETURN_IF_ERROR(prepare.Check().WithKeyPrefix("prepare"));
  SFSAT_RETURN_IF_ERROR(hull.Check().WithKeyPrefix("hull"));
  SFSAT_RETURN_IF_ERROR(edges.Check().WithKeyPrefix("edges"));
  SFSAT_RETURN_IF_ERROR(csps.Check().WithKeyPrefix("csps"));
  if (compute_csps && !compute_edges) return Status::Error("compute_csps: needs compute_edges");
  if ((compute_csps || color_surface_voxels) && !prepare.prepare_color) {
    return Status::Error("prepare.prepare_color: CSPs and surface colors need it");
  }
  return Status::Ok();
}

StatusOr<HullResult> ComputeFrameHull(const CameraRig& rig, const std::vector<cv::Mat>& images_bgr,
                                      const std::vector<cv::Mat>& masks,
                                      const HullPipelineOptions& options) {
  const auto start = Clock::now();
  SFSAT_RETURN_IF_ERROR(options.Check().WithContext("HullPipelineOptions"));
  HullResult result;
  SFSAT_ASSIGN_OR_RETURN(result.observation, PrepareFrame(rig, images_bgr, masks, options.prepare));
  const std::vector<SilhouetteView> views = SilhouetteViews(result.observation);
  SFSAT_ASSIGN_OR_RETURN(result.hull, CarveVisualHull(views, options.hull));
  // Depth maps and packed occupancy, built once for both users below.
  const bool csps = options.compute_edges && options.compute_csps &&
                    result.hull.num_occupied_voxels > 0 &&
                    options.csps.visibility == CspVisibility::kHullDepthMap;
  std::optional<HullVisibilityIndex> visibility;
  if ((csps || options.color_surface_voxels) && !result.hull.surface_voxels.empty()) {
    const auto index_start = Clock::now();
    visibility = BuildHullVisibilityIndex(result.hull, FrameCameras(result.observation),
                                          options.hull.num_threads);
    result.visibility_index_time_s = SecondsSince(index_start);
  }
  const HullVisibilityIndex* index = visibility ? &*visibility : nullptr;
  if (options.compute_edges && result.hull.num_occupied_voxels > 0) {
    BoundingEdgeOptions edge_options = options.edges;
    if (!edge_options.bounding_box) edge_options.bounding_box = result.hull.bounding_box;
    SFSAT_ASSIGN_OR_RETURN(result.edges, ComputeBoundingEdges(views, edge_options));
    if (options.compute_csps) {
      SFSAT_ASSIGN_OR_RETURN(
          result.csps, ExtractColoredSurfacePoints(result.observation, result.hull, result.edges,
                                                   options.csps, index));
    }
  }
  if (options.color_surface_voxels) {
    const auto color_start = Clock::now();
    result.surface_voxel_colors = ColorSurfaceVoxels(result.observation, result.hull,
                                                     options.csps.visibility_start_offset_voxels,
                                                     options.hull.num_threads, nullptr, index);
    result.color_time_s = SecondsSince(color_start);
  }
  result.total_time_s = SecondsSince(start);
  return result;
}

StatusOr<HullResult> ComputeFrameHull(const SequenceReader& sequence, int frame,
                                      const HullPipelineOptions& options) {
  const auto start = Clock::now();
  const SequenceInfo& info = sequence.info();
  if (frame < 0 || frame >= info.num_frames) {
    return Status::Error(sequence.dir() + ": frame " + std::to_string(frame) +
                         " is out of range (the sequence has " + std::to_string(info.num_frames) +
                         " frames)");
  }
  const CameraRig& rig = sequence.calibration();
  std::vector<cv::Mat> images(rig.size()), masks(rig.size());
  for (int c = 0; c < rig.size(); ++c) {
    SFSAT_ASSIGN_OR_RETURN(masks[c], sequence.ReadMask(c, frame));
    if (options.prepare.prepare_color) {
      SFSAT_ASSIGN_OR_RETURN(images[c], sequence.ReadImage(c, frame));
    }
  }
  const double read_time = SecondsSince(start);
  SFSAT_ASSIGN_OR_RETURN(HullResult result, ComputeFrameHull(rig, images, masks, options));
  result.frame = frame;
  result.read_time_s = read_time;
  result.total_time_s = SecondsSince(start);
  return result;
}

Status CheckHullNotEmpty(const VisualHull& hull) {
  if (hull.num_occupied_voxels > 0) return Status::Ok();
  return Status::Error("the visual hull is empty (0 occupied voxels): the silhouettes of the " +
                       std::to_string(hull.num_views) +
                       " cameras have no common point in the bounding volume; check that the "
                       "masks show the subject and that the calibration matches the images (a "
                       "camera facing away from the subject, absurd distortion)");
}

nlohmann::json HullSummaryJson(const HullResult& r, const HullPipelineOptions& o) {
  using nlohmann::json;
  const VisualHull& h = r.hull;
  json hull = {
      {"voxel_size_m", h.grid.voxel_size_m},
      {"grid_dims", {h.grid.dims.x(), h.grid.dims.y(), h.grid.dims.z()}},
      {"grid_origin_m",
       {h.grid.origin_in_world.x(), h.grid.origin_in_world.y(), h.grid.origin_in_world.z()}},
      {"num_views", h.num_views},
      {"num_occupied_voxels", h.num_occupied_voxels},
      {"num_surface_voxels", h.num_surface_voxels},
      {"volume_m3", h.volume_m3},
      {"empty_because_of_silhouettes", h.empty_because_of_silhouettes},
      {"num_block_tests", h.num_block_tests},
      {"num_voxel_tests", h.num_voxel_tests},
      {"bounding_box_time_s", h.bounding_box_time_s},
      {"carve_time_s", h.carve_time_s},
      {"surface_time_s", h.surface_time_s},
      {"total_time_s", h.total_time_s},
  };
  if (!h.bounding_box.isEmpty()) {
    hull["bounding_box_min_m"] = {h.bounding_box.min().x(), h.bounding_box.min().y(),
                                  h.bounding_box.min().z()};
    hull["bounding_box_max_m"] = {h.bounding_box.max().x(), h.bounding_box.max().y(),
                                  h.bounding_box.max().z()};
  }
  const BoundingEdgeResult& e = r.edges;
  json edges = {{"num_boundary_pixels", e.num_boundary_pixels},
                {"num_rays", e.num_rays},
                {"num_rays_with_edges", e.num_rays_with_edges},
                {"num_edges", e.num_edges},
                {"num_edges_per_view", e.num_edges_per_view},
                {"total_edge_length_m", e.total_edge_length_m},
                {"contour_time_s", e.contour_time_s},
                {"clip_time_s", e.clip_time_s},
                {"total_time_s", e.total_time_s}};
  const CspResult& c = r.csps;
  json csps = {{"num_edges", c.num_edges},
               {"num_samples", c.num_samples},
               {"num_csps", c.num_csps},
               {"num_rejected_too_few_views", c.num_rejected_too_few_views},
               {"num_rejected_high_variance", c.num_rejected_high_variance},
               {"num_rejected_not_distinctive", c.num_rejected_not_distinctive},
               {"num_csps_per_view", c.num_csps_per_view},
               {"num_visibility_tests", c.num_visibility_tests},
               {"time_s", c.time_s}};
  json options = OptionsToJson(o);
  options["compute_edges"] = o.compute_edges;
  options["compute_csps"] = o.compute_csps;
  return json{{"frame", r.frame},
              {"prepare_time_s", r.observation.prepare_time_s},
              {"read_time_s", r.read_time_s},
              {"surface_color_time_s", r.color_time_s},
              {"visibility_index_time_s", r.visibility_index_time_s},
              {"total_time_s", r.total_time_s},
              {"hull", hull},
              {"edges", edges},
              {"csps", csps},
              {"options", options}};
}

}  // namespace sfsat
