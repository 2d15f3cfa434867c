// Visibility for rigid alignment by the reverse approach (Cheung et al. Part I
// §4, docs/algorithms.md §3): instead of moving a point into the other frame and
// asking whether the other frame's surface hides it, move the camera. A point X
// of frame a, carried into frame b by the motion M (b_from_a), is seen by camera
// k of frame b exactly as X is seen at time a by the virtual camera whose
// cam_from_world is cam_from_world^k * M (centre M^-1 C^k); the test runs
// against frame a's own visual hull, which holds X on its surface whatever M is.
//
// The test itself is that of CSP extraction (tracker/sfs/hull_depth_map.h): the
// segment from the point, started start_offset_voxels towards the camera, to the
// camera centre crosses no occupied voxel; per-camera depth maps of the hull's
// surface voxels make most tests a lookup (a hull carved without surface voxels
// marches every test). A point must also project into the camera's image. This is
// the visibility of rigid alignment (tracker/align/rigid_alignment.h).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/camera/camera.h"
#include "core/geometry/rigid3.h"
#include "tracker/sfs/occupancy_bricks.h"
#include "tracker/sfs/visual_hull.h"

namespace sfsat {

// The cameras that see the points X of a frame as `cameras` see points_moved
// = world_from_points * X: camera.cam_from_world * world_from_points.
std::vector<Camera> MovedCameras(const std::vector<Camera>& cameras,
                                 const Rigid3d& world_from_points);

// flags[k][i] = 1 when points_in_world[i] is visible in cameras[k] against the
// hull (see the header comment). bricks = PackOccupancy(hull.grid). Cameras run
// on num_threads threads; the flags do not depend on it.
std::vector<std::vector<uint8_t>> HullVisibilityFlags(
    const VisualHull& hull, const OccupancyBricks& bricks, const std::vector<Camera>& cameras,
    const std::vector<Eigen::Vector3d>& points_in_world, double start_offset_voxels,
    int num_threads);

}  // namespace sfsat
