#include "renderer/sequence/render_sequence.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "core/camera/calibration_io.h"
#include "core/ground_truth/ground_truth.h"
#include "core/image/image_io.h"
#include "core/io/bvh.h"
#include "core/util/progress_bar.h"
#include "core/util/task_pool.h"
#include "renderer/avatar/skinning.h"
#include "renderer/noise/sensor_noise.h"
#include "renderer/sequence/contact_sheet.h"
#include "renderer/sequence/mesh_export.h"

namespace sfsat {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

Status EnsureDir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Status::Error(dir.string() + ": cannot create directory: " + ec.message());
  return Status::Ok();
}

}  // namespace

Status SequenceRenderOptions::Check() const {
  SFSAT_RETURN_IF_ERROR(render.Check().WithContext("render options"));
  if (posed_mesh_every < 0) return Status::Error("posed_mesh_every: expected >= 0");
  if (contact_sheet_frame < -2) return Status::Error("contact_sheet_frame: expected >= -2");
  if (num_render_contexts < 1) return Status::Error("num_render_contexts: expected >= 1");
  return NoiseProfileByName(noise_profile).status();
}

namespace {

// The ground truth's folders and exact calibration (the sequence's own
// calibration, written by SequenceWriter, is the perturbed one).
Status CreateGroundTruthFolders(const fs::path& gt_dir, const CameraRig& rig,
                                const SequenceRenderOptions& options) {
  SFSAT_RETURN_IF_ERROR(EnsureDir(gt_dir));
  SFSAT_RETURN_IF_ERROR(WriteEasyMocapCalibration((gt_dir / "intri.yml").string(),
                                                  (gt_dir / "extri.yml").string(), rig));
  for (const Camera& cam : rig.cameras) {
    SFSAT_RETURN_IF_ERROR(EnsureDir(gt_dir / "labels" / cam.name));
    SFSAT_RETURN_IF_ERROR(EnsureDir(gt_dir / "depth" / cam.name));
  }
  if (options.posed_mesh_every > 0) SFSAT_RETURN_IF_ERROR(EnsureDir(gt_dir / "meshes"));
  return Status::Ok();
}

// The ground truth that the skeleton alone gives: tables, motion.bvh and the
// reference-pose mesh.
Status WriteSkeletonGroundTruth(const Avatar& avatar, const std::vector<BodyPart>& vertex_parts,
                                const std::vector<SkeletonPose>& poses,
                                const SkeletonPose& reference_pose, double fps,
                                const fs::path& gt_dir) {
  const Skeleton& skeleton = avatar.skeleton;
  GroundTruth gt;
  gt.skeleton = skeleton;
  gt.reference_pose = reference_pose;
  const std::vector<Rigid3d> world_from_joint_reference = skeleton.WorldFromJoint(reference_pose);
  gt.frames.reserve(poses.size());
  for (const SkeletonPose& pose : poses) {
    gt.frames.push_back(ComputeGroundTruthFrame(skeleton, skeleton.WorldFromJoint(pose),
                                                world_from_joint_reference));
  }
  SFSAT_RETURN_IF_ERROR(WriteGroundTruthTables(gt_dir.string(), gt));
  SFSAT_ASSIGN_OR_RETURN(const BvhMotion bvh, SkeletonMotionToBvh(skeleton, poses, fps));
  SFSAT_RETURN_IF_ERROR(WriteBvh((gt_dir / "motion.bvh").string(), bvh));

  std::vector<Eigen::Vector3f> positions, normals;
  SkinMesh(avatar.mesh, SkinMatrices(skeleton, reference_pose), &positions, &normals);
  return WritePosedMeshPly((gt_dir / "mesh_reference.ply").string(), avatar, vertex_parts,
                           positions);
}

// What the per-view writing tasks of a frame share.
struct ViewWriteContext {
  const SequenceWriter* writer;
  const NoiseProfile* noise;
  const fs::path* gt_dir;
  uint64_t seed;
};

// Queues the writing of one rendered view: sensor noise, image, mask, labels
// and depth; sheet_slot (nullable) receives the noisy image and mask.
void SubmitViewWrite(const ViewWriteContext& ctx, std::shared_ptr<RenderedView> view, int cam,
                     int frame, const std::string& cam_name, RenderedView* sheet_slot,
                     TaskPool* pool) {
  const SequenceWriter& writer = *ctx.writer;
  const NoiseProfile& noise = *ctx.noise;
  const fs::path& gt_dir = *ctx.gt_dir;
  const uint64_t seed = ctx.seed;
  pool->Submit([&writer, &noise, &gt_dir, view, cam, frame, seed, cam_name, sheet_slot]() {
    ApplyImageNoise(noise, seed, cam, frame, &view->color_bgr);
    ApplySilhouetteNoise(noise, seed, cam, frame, &view->mask);
    SFSAT_RETURN_IF_ERROR(writer.WriteImage(cam, frame, view->color_bgr));
    SFSAT_RETURN_IF_ERROR(writer.WriteMask(cam, frame, view->mask));
    const std::string name = FrameFileName(frame);
    SFSAT_RETURN_IF_ERROR(
        WriteLabelPng((gt_dir / "labels" / cam_name / name).string(), view->labels));
    SFSAT_RETURN_IF_ERROR(
        WriteDepthPng((gt_dir / "depth" / cam_name / name).string(), view->depth_mm));
    if (sheet_slot != nullptr) {  // each camera's slot is written by one task only
      sheet_slot->color_bgr = view->color_bgr;
      sheet_slot->mask = view->mask;
    }
    return Status::Ok();
  });
}

}  // namespace

StatusOr<SequenceRenderSummary> RenderSequence(const Avatar& avatar, const CameraRig& rig,
                                               const std::vector<SkeletonPose>& poses,
                                               const SkeletonPose& reference_pose,
                                               SequenceInfo info, const std::string& out_dir,
                                               const SequenceRenderOptions& options) {
  const Clock::time_point start = Clock::now();
  SFSAT_RETURN_IF_ERROR(options.Check());
  if (poses.empty()) return Status::Error("no frames to render");
  if (rig.size() == 0) return Status::Error("the rig has no cameras");
  const int width = rig.cameras[0].intrinsics.width;
  const int height = rig.cameras[0].intrinsics.height;
  for (const Camera& cam : rig.cameras) {
    if (cam.intrinsics.width != width || cam.intrinsics.height != height) {
      return Status::Error("camera " + cam.name + ": every camera must have the same image size");
    }
  }
  SFSAT_ASSIGN_OR_RETURN(const NoiseProfile noise, NoiseProfileByName(options.noise_profile));

  const int num_frames = static_cast<int>(poses.size());
  const int num_cameras = rig.size();
  info.num_frames = num_frames;
  info.width = width;
  info.height = height;
  info.camera_names.clear();
  for (const Camera& cam : rig.cameras) info.camera_names.push_back(cam.name);
  info.provenance["noise_profile"] = options.noise_profile;
  info.provenance["seed"] = options.seed;

  // The tracker reads the perturbed calibration; gt/ keeps the exact one.
  const CameraRig tracker_rig = PerturbCalibration(noise, options.seed, rig);
  SFSAT_ASSIGN_OR_RETURN(SequenceWriter writer,
                         SequenceWriter::Create(out_dir, info, tracker_rig, options.overwrite));
  const fs::path gt_dir = fs::path(out_dir) / "gt";
  SFSAT_RETURN_IF_ERROR(CreateGroundTruthFolders(gt_dir, rig, options));

  MultiCameraRenderOptions render_options;
  render_options.render = options.render;
  render_options.render.width = width;
  render_options.render.height = height;
  render_options.num_contexts = std::min(options.num_render_contexts, num_cameras);
  SFSAT_ASSIGN_OR_RETURN(std::unique_ptr<MultiCameraRenderer> renderer,
                         MultiCameraRenderer::Create(render_options));
  const std::vector<BodyPart> vertex_parts = avatar.VertexParts();
  SFSAT_RETURN_IF_ERROR(renderer->SetMesh(avatar.mesh, vertex_parts));
  SFSAT_RETURN_IF_ERROR(
      WriteSkeletonGroundTruth(avatar, vertex_parts, poses, reference_pose, info.fps, gt_dir));

  const int sheet_frame = options.contact_sheet_frame == -1   ? num_frames / 2
                          : options.contact_sheet_frame == -2 ? -1
                                                              : options.contact_sheet_frame;
  if (sheet_frame >= num_frames) {
    return Status::Error("contact_sheet_frame " + std::to_string(sheet_frame) +
                         ": the sequence has only " + std::to_string(num_frames) + " frames");
  }
  std::vector<RenderedView> sheet_views(sheet_frame >= 0 ? num_cameras : 0);

  // Writers hold at most two frames' worth of images in flight.
  TaskPool pool(options.num_writer_threads, 2 * num_cameras);
  ProgressBar progress("render " + (info.scenario.empty() ? out_dir : info.scenario), num_frames,
                       "frames", options.show_progress);
  SequenceRenderSummary summary;
  summary.num_frames = num_frames;
  summary.num_cameras = num_cameras;
  const ViewWriteContext write_context{&writer, &noise, &gt_dir, options.seed};

  std::vector<Eigen::Vector3f> positions, normals;
  for (int frame = 0; frame < num_frames; ++frame) {
    Clock::time_point t0 = Clock::now();
    SkinMesh(avatar.mesh, SkinMatrices(avatar.skeleton, poses[frame]), &positions, &normals);
    summary.skin_seconds += SecondsSince(t0);
    if (options.posed_mesh_every > 0 && frame % options.posed_mesh_every == 0) {
      auto posed = std::make_shared<std::vector<Eigen::Vector3f>>(positions);
      const std::string path =
          (gt_dir / "meshes" / fs::path(FrameFileName(frame)).replace_extension(".ply")).string();
      pool.Submit([&avatar, &vertex_parts, posed, path]() {
        return WritePosedMeshPly(path, avatar, vertex_parts, *posed);
      });
    }
    t0 = Clock::now();
    std::vector<RenderedView> views;
    SFSAT_RETURN_IF_ERROR(renderer->Render(rig.cameras, positions, normals, &views)
                              .WithContext("frame " + std::to_string(frame)));
    summary.render_seconds += SecondsSince(t0);
    for (int cam = 0; cam < num_cameras; ++cam) {
      summary.num_empty_masks += cv::countNonZero(views[cam].mask) == 0;
      auto view = std::make_shared<RenderedView>(std::move(views[cam]));
      if (frame == sheet_frame) {
        sheet_views[cam].labels = view->labels.clone();
      }
      RenderedView* sheet_slot = frame == sheet_frame ? &sheet_views[cam] : nullptr;
      SubmitViewWrite(write_context, std::move(view), cam, frame, rig.cameras[cam].name, sheet_slot,
                      &pool);
    }
    progress.Set(frame + 1);
  }
  SFSAT_RETURN_IF_ERROR(pool.Finish());
  progress.Finish();

  if (sheet_frame >= 0) {
    const cv::Mat sheet = MakeSequenceContactSheet(rig, sheet_views, sheet_frame);
    SFSAT_RETURN_IF_ERROR(WritePng((fs::path(out_dir) / "contact_sheet.png").string(), sheet));
  }
  SFSAT_RETURN_IF_ERROR(writer.Finalize());

  summary.total_seconds = SecondsSince(start);
  const double camera_frames = static_cast<double>(num_frames) * num_cameras;
  summary.render_camera_frames_per_s =
      summary.render_seconds > 0 ? camera_frames / summary.render_seconds : 0;
  summary.total_camera_frames_per_s =
      summary.total_seconds > 0 ? camera_frames / summary.total_seconds : 0;
  return summary;
}

}  // namespace sfsat
