// The outer surface of a visual hull: its surface voxels that touch the space
// outside the body. A view whose silhouette has a hole carves a cavity inside
// the hull; the cavity's walls are surface voxels too, but no camera sees them
// and they are not the body's surface. A surface voxel is outer when one of its
// 6-neighbours is outside the grid or empty and connected to the grid's border
// through empty voxels (a flood fill of the empty space from the border).
#pragma once

#include <cstdint>
#include <vector>

#include "tracker/sfs/visual_hull.h"

namespace sfsat {

// Per entry of hull.surface_voxels: 1 when it is on the outer surface.
std::vector<uint8_t> OuterSurfaceVoxels(const VisualHull& hull);

}  // namespace sfsat
