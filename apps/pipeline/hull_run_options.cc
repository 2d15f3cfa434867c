#include "apps/pipeline/hull_run_options.h"

namespace sfsat {

HullPipelineOptions ToHullPipelineOptions(const HullRunOptions& o) {
  HullPipelineOptions options;
  options.hull.voxel_size_m = o.voxel_size_mm * 1e-3;
  options.hull.max_missed_views = o.max_missed_views;
  options.hull.outside_image =
      o.outside_unconstrained ? OutsideImagePolicy::kUnconstrained : OutsideImagePolicy::kEmpty;
  if (o.conservative) options.hull.carving = CarvingMode::kConservative;
  options.prepare.num_threads = o.threads;
  options.hull.num_threads = o.threads;
  options.edges.outside_image = options.hull.outside_image;
  options.edges.boundary_step_px = o.boundary_step_px;
  options.edges.num_threads = o.threads;
  options.csps.num_threads = o.threads;
  options.csps.visibility_spacing_m = o.csp_visibility_spacing_mm * 1e-3;
  options.compute_csps = !o.no_csps;
  return options;
}

void AddHullRunOptions(CLI::App& cmd, HullRunOptions* o) {
  cmd.add_option("--voxel-size-mm", o->voxel_size_mm, "Voxel edge (mm)")->capture_default_str();
  cmd.add_option("--max-missed-views", o->max_missed_views,
                 "Silhouettes a voxel may fall outside of")
      ->capture_default_str();
  cmd.add_flag("--outside-unconstrained", o->outside_unconstrained,
               "Points projecting outside an image, beyond a side its silhouette reaches, are "
               "not constrained by it");
  cmd.add_flag("--conservative", o->conservative,
               "Conservative carving: keep voxels whose projected cube touches every "
               "silhouette (contains the shape; default: test voxel centres)");
  cmd.add_option("--boundary-step-px", o->boundary_step_px,
                 "Use every n-th silhouette boundary pixel for bounding edges")
      ->capture_default_str();
  cmd.add_option("--csp-visibility-spacing-mm", o->csp_visibility_spacing_mm,
                 "Test CSP visibility at points this far apart along an edge, shared by the "
                 "samples nearest to each (0: at every sample)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  cmd.add_option("--threads", o->threads, "Worker threads")->capture_default_str();
  cmd.add_flag("--no-csps", o->no_csps, "Skip colored surface points");
}

}  // namespace sfsat
