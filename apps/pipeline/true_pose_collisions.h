// The tracker's collision test (tracker/track/part_collisions.h) at the true poses
// of a sequence: how often the local-minima remedy would take a true pose for a
// tracking error. The true states come from the ground truth
// (metrics/track/true_state.h); the collision options from the tracker options
// (remedy.collisions), so a configuration can be checked before it is used.
#pragma once

#include <string>
#include <vector>

#include "core/util/status.h"
#include "tracker/track/tracker_options.h"

namespace sfsat {

struct TruePoseCollisionFrame {
  int frame = 0;
  std::vector<std::string> collisions;  // "left_lower_arm-torso_spine" (CollisionName)
};

struct TruePoseCollisions {
  int num_frames = 0;                           // frames tested
  std::vector<TruePoseCollisionFrame> flagged;  // frames with a collision, in order
};

// Tests frames [first, last] (last = -1: the sequence's last frame) of
// sequence_dir posed at their true states of the model in model_dir.
StatusOr<TruePoseCollisions> FindTruePoseCollisions(const std::string& model_dir,
                                                    const std::string& sequence_dir, int first,
                                                    int last, const TrackerOptions& options);

}  // namespace sfsat
