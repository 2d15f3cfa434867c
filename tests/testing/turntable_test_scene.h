// The turntable object (tests/testing/turntable_object.h) rendered as the
// modeling stage's input. A frame of the object moved by M_j, seen by fixed
// cameras, is the still object seen by the cameras moved by M_j (cam_from_world
// * M_j), so the texture moves with the object.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "core/geometry/rigid3.h"
#include "tests/testing/sfs_test_scene.h"
#include "tests/testing/turntable_object.h"
#include "tracker/model/turntable_input.h"

namespace sfsat::testing {

// The frames of the object turned by `motions`, seen by rig.
inline TurntableInput RenderTurntable(const Scene& scene, const CameraRig& rig,
                                      const std::vector<Rigid3d>& motions) {
  TurntableInput input;
  for (size_t j = 0; j < motions.size(); ++j) {
    CameraRig moved = rig;
    for (Camera& c : moved.cameras) c.cam_from_world = c.cam_from_world * motions[j];
    const RenderedFrame f = Render(scene, moved);
    TurntableFrameImages frame;
    frame.frame = static_cast<int>(j);
    frame.rig = rig;
    frame.images_bgr = f.images;
    frame.masks = f.masks;
    input.frames.push_back(std::move(frame));
  }
  return input;
}

}  // namespace sfsat::testing
