// The SFS pipeline settings a user sets on the command line, in the units they
// type (millimetres), shared by `sfsat hull`, `sfsat eval hull` and `sfsat demo`,
// and their translation into tracker/sfs's HullPipelineOptions (metres).
#pragma once

#include <CLI/CLI.hpp>

#include "tracker/sfs/frame_hull.h"

namespace sfsat {

struct HullRunOptions {
  double voxel_size_mm = 5.0;
  int max_missed_views = 0;
  // Points outside an image, beyond a side its silhouette reaches, are not
  // constrained by that view (silhouette_view.h); default: outside = empty.
  bool outside_unconstrained = false;
  bool conservative = false;  // CarvingMode::kConservative (contains the shape)
  int boundary_step_px = 2;
  // CspOptions.visibility_spacing_m in mm (0: visibility at every sample).
  double csp_visibility_spacing_mm = 10.0;
  int threads = 2;
  bool no_csps = false;
};

HullPipelineOptions ToHullPipelineOptions(const HullRunOptions& o);

// Adds --voxel-size-mm, --max-missed-views, --outside-unconstrained,
// --conservative, --boundary-step-px, --csp-visibility-spacing-mm, --threads
// and --no-csps to a command.
void AddHullRunOptions(CLI::App& cmd, HullRunOptions* o);

}  // namespace sfsat
