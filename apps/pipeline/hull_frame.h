// `sfsat hull` as a library call: the visual hull, bounding edges and colored
// surface points of one frame (tracker/sfs/frame_hull.h), written as
//   DIR/hull_surface.ply  surface voxel centres, colored by the views that see them
//   DIR/csps.ply          colored surface points (label "camera" = generating view)
//   DIR/summary.json      counts, timings and the effective options
#pragma once

#include <string>

#include "apps/pipeline/option_sources.h"
#include "core/util/status.h"
#include "tracker/sfs/frame_hull.h"

namespace sfsat {

struct HullFrameRunOptions {
  std::string sequence;
  std::string output;
  int frame = 0;
  OptionSources options;  // HullRunOptions keys (apps/pipeline/hull_run_options.h)
  bool ascii = false;     // ASCII PLY instead of binary
  bool force = false;     // replace a non-empty output that is not a hull output
};

// Writes the two PLYs of a frame's result into dir (created if needed).
Status WriteHullPlys(const std::string& dir, const HullResult& result, bool ascii);

Status RunHullFrame(const HullFrameRunOptions& options);

}  // namespace sfsat
