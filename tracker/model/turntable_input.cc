#include "tracker/model/turntable_input.h"

#include <opencv2/core.hpp>

#include "core/util/parallel_for.h"

namespace sfsat {
namespace {

bool SameCamera(const Camera& a, const Camera& b) {
  const CameraIntrinsics& x = a.intrinsics;
  const CameraIntrinsics& y = b.intrinsics;
  const bool intrinsics = x.width == y.width && x.height == y.height && x.fx == y.fx &&
                          x.fy == y.fy && x.cx == y.cx && x.cy == y.cy && x.k1 == y.k1 &&
                          x.k2 == y.k2 && x.p1 == y.p1 && x.p2 == y.p2 && x.k3 == y.k3;
  const Rigid3d& p = a.cam_from_world;
  const Rigid3d& q = b.cam_from_world;
  const bool pose = p.rotation.coeffs().isApprox(q.rotation.coeffs(), 1e-12) &&
                    (p.translation - q.translation).norm() <= 1e-12;
  return a.name == b.name && intrinsics && pose;
}

}  // namespace

Status ValidateTurntableInput(const TurntableInput& input) {
  if (input.frames.size() < 2) {
    return Status::Error(
        "a turntable sequence needs at least 2 frames (the subject must turn), "
        "got " +
        std::to_string(input.frames.size()));
  }
  const CameraRig& rig = input.rig();
  if (rig.cameras.empty())
    return Status::Error("frame " + std::to_string(input.frames[0].frame) + ": no camera");
  for (const TurntableFrameImages& f : input.frames) {
    const std::string where = "frame " + std::to_string(f.frame);
    if (f.rig.size() != rig.size()) {
      return Status::Error(where + ": " + std::to_string(f.rig.size()) + " cameras, frame " +
                           std::to_string(input.frames[0].frame) + " has " +
                           std::to_string(rig.size()) + " (the cameras must not change)");
    }
    if (f.images_bgr.size() != rig.cameras.size() || f.masks.size() != rig.cameras.size()) {
      return Status::Error(where + ": expected one image and one mask per camera (" +
                           std::to_string(rig.size()) + "), got " +
                           std::to_string(f.images_bgr.size()) + " images and " +
                           std::to_string(f.masks.size()) + " masks");
    }
    for (size_t k = 0; k < rig.cameras.size(); ++k) {
      const Camera& camera = f.rig.cameras[k];
      const std::string cam = where + ", camera '" + camera.name + "'";
      if (!SameCamera(camera, rig.cameras[k])) {
        return Status::Error(cam + ": differs from frame " + std::to_string(input.frames[0].frame) +
                             "'s camera '" + rig.cameras[k].name +
                             "' (the cameras must stay put while the turntable turns)");
      }
      const cv::Size size(camera.intrinsics.width, camera.intrinsics.height);
      const std::string mask =
          k < f.mask_paths.size() ? f.mask_paths[k] + " (" + cam + ")" : cam + ", mask";
      if (f.masks[k].type() != CV_8UC1 || f.masks[k].size() != size) {
        return Status::Error(mask + ": expected an 8-bit mask of " + std::to_string(size.width) +
                             "x" + std::to_string(size.height));
      }
      if (f.images_bgr[k].type() != CV_8UC3 || f.images_bgr[k].size() != size) {
        return Status::Error(cam + ": expected an 8-bit color image of " +
                             std::to_string(size.width) + "x" + std::to_string(size.height));
      }
      if (cv::countNonZero(f.masks[k]) == 0) {
        return Status::Error(mask + ": the silhouette is empty (no foreground pixel)");
      }
    }
  }
  return Status::Ok();
}

StatusOr<TurntableInput> ReadTurntableInput(const SequenceReader& sequence,
                                            const std::vector<int>& frames, int num_threads) {
  std::vector<int> wanted = frames;
  const int num_frames = sequence.info().num_frames;
  if (wanted.empty()) {
    for (int f = 0; f < num_frames; ++f) wanted.push_back(f);
  }
  for (int f : wanted) {
    if (f < 0 || f >= num_frames) {
      return Status::Error(sequence.dir() + ": frame " + std::to_string(f) +
                           " is out of range (the sequence has " + std::to_string(num_frames) +
                           " frames)");
    }
  }
  const CameraRig& rig = sequence.calibration();
  TurntableInput input;
  input.frames.resize(wanted.size());
  const int64_t num_files = static_cast<int64_t>(wanted.size()) * rig.size();
  std::vector<Status> errors(num_files);
  for (size_t i = 0; i < wanted.size(); ++i) {
    TurntableFrameImages& f = input.frames[i];
    f.frame = wanted[i];
    f.rig = rig;
    f.images_bgr.resize(rig.size());
    f.masks.resize(rig.size());
    for (int k = 0; k < rig.size(); ++k) f.mask_paths.push_back(sequence.MaskPath(k, f.frame));
  }
  ParallelFor(num_files, NumWorkers(num_threads, num_files), [&](int64_t item, int) {
    TurntableFrameImages& f = input.frames[item / rig.size()];
    const int k = static_cast<int>(item % rig.size());
    StatusOr<cv::Mat> image = sequence.ReadImage(k, f.frame);
    StatusOr<cv::Mat> mask = sequence.ReadMask(k, f.frame);
    if (!image.ok()) {
      errors[item] = image.status();
    } else if (!mask.ok()) {
      errors[item] = mask.status();
    } else {
      f.images_bgr[k] = std::move(*image);
      f.masks[k] = std::move(*mask);
    }
  });
  for (const Status& s : errors) SFSAT_RETURN_IF_ERROR(s);
  SFSAT_RETURN_IF_ERROR(ValidateTurntableInput(input));
  return input;
}

}  // namespace sfsat
