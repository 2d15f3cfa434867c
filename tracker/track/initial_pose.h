// The first frame's start (initialisation): the given initial state, or the
// model's reference pose placed by an automatic torso search, or the reference
// pose itself (TrackerOptions: initial_state, torso_search).
//
// The torso search: the translation puts the centroid of the model's points on
// the centroid of the frame's visual hull; of torso_search_yaw_steps rotations
// about the vertical axis (through the torso pivot) it keeps the one whose moved
// points score the lowest forward error (the silhouette and color terms of the
// alignment, on a subsample of at most about 3000 points, with z-buffer
// visibility). Beyond the paper (Part II §3.3 starts from a given pose).
#pragma once

#include <vector>

#include "tracker/track/tracker_options.h"
#include "tracker/track/tracking_frame.h"
#include "tracker/track/tracking_model.h"

namespace sfsat {

// The state the first frame's alignment starts from (see the top).
std::vector<double> InitialPose(const TrackingModel& model, const TrackerOptions& options,
                                const TrackingFrame& frame);

// The torso search's `count` best yaws, each at least 90 degrees from the better
// ones (the silhouettes hardly tell front from back, so the runner-up is often the
// turned-about body), best first: the reference pose with the torso block placed.
// The zero state alone when the frame's hull is empty.
std::vector<std::vector<double>> TorsoPoseHypotheses(const TrackingModel& model,
                                                     const TrackerOptions& options,
                                                     const TrackingFrame& frame, int count);

// The torso search alone: the best of TorsoPoseHypotheses.
std::vector<double> SearchTorsoPose(const TrackingModel& model, const TrackerOptions& options,
                                    const TrackingFrame& frame);

}  // namespace sfsat
