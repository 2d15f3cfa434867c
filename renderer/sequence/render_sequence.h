// Rendering a whole sequence with ground truth (docs/sequence_format.md).
//
// Given an avatar, a calibrated rig and per-frame poses, RenderSequence writes
// the sequence directory: color images and silhouettes per camera and frame,
// the calibration the tracker reads (perturbed by the noise profile), and gt/:
// exact calibration, skeleton and pose tables, joint angles, motion.bvh, the
// reference mesh, per-frame posed meshes, part labels and depth.
//
// Pipeline: per frame, skin the mesh on the CPU once, render every camera
// (MultiCameraRenderer: two GL contexts on their own threads by default, each
// camera always on the same one; llvmpipe parallelises rasterisation within
// each), and hand
// the images to a pool of writer threads that apply sensor noise and encode
// PNGs, so PNG encoding overlaps rendering instead of serialising the pipeline.
// Noise is seeded by (seed, camera, frame), so output is byte-identical for a
// given seed whatever the thread timing.
#pragma once

#include <string>
#include <vector>

#include "core/camera/rig.h"
#include "core/sequence/sequence.h"
#include "core/skeleton/skeleton.h"
#include "core/util/status.h"
#include "renderer/avatar/avatar.h"
#include "renderer/render/frame_renderer.h"
#include "renderer/render/multi_camera_renderer.h"

namespace sfsat {

struct SequenceRenderOptions {
  // Backend, MSAA, lighting, background. width/height are taken from the rig.
  RenderOptions render;
  // "clean", "realistic" or "harsh" (renderer/noise/sensor_noise.h).
  std::string noise_profile = "clean";
  // Seeds sensor noise and calibration error.
  uint64_t seed = 1;
  // Frame shown in contact_sheet.png; -1 = the middle frame; -2 = no sheet.
  int contact_sheet_frame = -1;
  // Posed meshes gt/meshes/<frame>.ply (for shape metrics at any frame): every
  // posed_mesh_every-th frame, 0 = none. About 0.5 MB per frame.
  int posed_mesh_every = 1;
  // PNG writer threads; 0 = hardware concurrency.
  int num_writer_threads = 0;
  // GL contexts rendering cameras in parallel (MultiCameraRenderOptions), at
  // most one per camera. A second context overlaps llvmpipe's single-threaded
  // vertex and binning work with the other's rasterization, which gains on an
  // idle machine with spare cores and nothing on a loaded one. Images do not
  // depend on it.
  int num_render_contexts = 2;
  // Progress lines on stderr.
  bool show_progress = true;
  // Overwrite an existing sequence directory.
  bool overwrite = true;

  Status Check() const;
};

struct SequenceRenderSummary {
  int num_frames = 0;
  int num_cameras = 0;
  double skin_seconds = 0;                // CPU skinning, all frames
  double render_seconds = 0;              // GL draw + readback, all camera-frames
  double total_seconds = 0;               // wall time including PNG writing and ground truth
  double render_camera_frames_per_s = 0;  // camera-frames / render_seconds
  double total_camera_frames_per_s = 0;   // camera-frames / total_seconds
  // Camera-frames whose rendered silhouette (before silhouette noise) has no
  // foreground pixel: the subject is out of that camera's view.
  int num_empty_masks = 0;
};

// `info` supplies fps, scenario name and provenance; frame count, camera names
// and image size are filled from `poses` and `rig`.
StatusOr<SequenceRenderSummary> RenderSequence(const Avatar& avatar, const CameraRig& rig,
                                               const std::vector<SkeletonPose>& poses,
                                               const SkeletonPose& reference_pose,
                                               SequenceInfo info, const std::string& out_dir,
                                               const SequenceRenderOptions& options);

}  // namespace sfsat
