// The body-shape stage (tracker/model) on the default avatar's turntable: 8
// cameras at 640x480 (core's default ring), 30 frames turning 11.7 degrees each
// about an axis 4 cm off the body, rendered once by the renderer library (the
// still avatar seen by the ring moved by each frame's motion, which is the
// turning avatar seen by the ring).
//
// The pieces of the 15 s target on 2 cores for aligning the 30 frames and
// refining: one frame's preparation and one frame-to-frame alignment, the
// coarse yaw search of the first step, and the carve of the 240-view refined
// hull. Then the one-joint stage on a rendered elbow exercise, whole.
// Times are wall clock (UseRealTime); the CPU column is the whole process's
// (MeasureProcessCPUTime), so CPU ~ 2x wall means both cores worked. Measured
// figures and the machine's load: docs/modeling.md.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "core/camera/rig.h"
#include "renderer/avatar/procedural_avatar.h"
#include "renderer/render/frame_renderer.h"
#include "renderer/sequence/render_sequence.h"
#include "scenarios/protocol/modeling_protocol.h"
#include "tracker/model/coarse_yaw_search.h"
#include "tracker/model/hull_refinement.h"
#include "tracker/model/one_joint_sfs.h"
#include "tracker/model/reference_frame_alignment.h"
#include "tracker/model/rigid_frame.h"
#include "tracker/model/turntable_shape.h"
#include "tracker/sfs/silhouette_cone_box.h"

namespace sfsat {
namespace {

template <typename T>
T OrDie(StatusOr<T> value, const char* what) {
  if (!value.ok()) {
    std::fprintf(stderr, "model_benchmark: %s: %s\n", what, value.message().c_str());
    std::exit(1);
  }
  return std::move(*value);
}

void OrDie(const Status& status, const char* what) {
  if (!status.ok()) {
    std::fprintf(stderr, "model_benchmark: %s: %s\n", what, status.message().c_str());
    std::exit(1);
  }
}

constexpr int kNumFrames = 30;

Rigid3d FrameMotion(int j) {
  const Eigen::Vector3d axis(0.02, 0.035, 0.0);  // 4 cm from the avatar's root
  const Eigen::Quaterniond q(Eigen::AngleAxisd(j * 11.7 * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
  return Rigid3d(q, axis - q * axis);
}

const TurntableInput& Turntable() {
  static const TurntableInput* input = [] {
    auto* t = new TurntableInput;
    const CameraRig rig = MakeRingRig(RingRigOptions());
    const Avatar avatar = OrDie(MakeProceduralAvatar(ProceduralAvatarParams()), "avatar");
    auto renderer = OrDie(FrameRenderer::Create(RenderOptions()), "renderer");
    OrDie(renderer->SetMesh(avatar.mesh, avatar.VertexParts()), "mesh");
    for (int j = 0; j < kNumFrames; ++j) {
      TurntableFrameImages frame;
      frame.frame = j;
      frame.rig = rig;
      for (const Camera& camera : rig.cameras) {
        Camera moved = camera;
        moved.cam_from_world = camera.cam_from_world * FrameMotion(j);
        RenderedView view;
        OrDie(renderer->Render(moved, avatar.mesh.positions, avatar.mesh.normals, &view), "render");
        frame.images_bgr.push_back(view.color_bgr.clone());
        frame.masks.push_back(view.mask.clone());
      }
      t->frames.push_back(std::move(frame));
    }
    return t;
  }();
  return *input;
}

// The alignment as the command line runs it: both cores.
RigidAlignmentOptions TwoThreadAlignment() {
  RigidAlignmentOptions options;
  options.num_threads = 2;
  return options;
}

RigidFrame Prepare(int j, std::vector<PackedCameraImage>* reuse = nullptr) {
  const TurntableFrameImages& f = Turntable().frames[j];
  return OrDie(PrepareRigidFrame(j, f.rig, f.images_bgr, f.masks, RigidFrameOptions(), reuse),
               "prepare");
}

// One frame's SFS for the alignment: image preparation, the 1 cm hull, bounding
// edges from every second boundary pixel, CSPs, packing into the buffers of the
// frame before (as the turntable alignment does).
void BM_PrepareRigidFrame(benchmark::State& state) {
  Turntable();
  std::vector<PackedCameraImage> buffers;
  for (auto _ : state) {
    RigidFrame frame = Prepare(1, &buffers);
    buffers = std::move(frame.packed);
  }
}
BENCHMARK(BM_PrepareRigidFrame)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

// One frame-to-frame alignment (frame 1 to frame 0), from the
// constant-velocity-like start of one frame's turn less 2 degrees.
void BM_AlignToReferenceFrame(benchmark::State& state) {
  const RigidFrame reference = Prepare(0), frame = Prepare(1);
  const Rigid3d start =
      Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(-2.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ())),
              Eigen::Vector3d::Zero()) *
      FrameMotion(1);
  int iterations = 0;
  for (auto _ : state) {
    Rigid3d motion = start;
    const ReferenceAlignmentSummary s =
        OrDie(AlignToReferenceFrame(reference, frame, TwoThreadAlignment(), &motion), "align");
    iterations = s.num_lm_iterations;
  }
  state.counters["lm_iterations"] = iterations;
  state.counters["points"] = static_cast<double>(reference.points.size());
}
BENCHMARK(BM_AlignToReferenceFrame)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

// The coarse yaw search of the first step (12 candidates, 3 aligned in full).
void BM_CoarseYawSearch(benchmark::State& state) {
  const RigidFrame reference = Prepare(0), frame = Prepare(1);
  for (auto _ : state) {
    benchmark::DoNotOptimize(OrDie(
        SearchYaw(reference, frame, TwoThreadAlignment(), CoarseYawSearchOptions()), "search"));
  }
}
BENCHMARK(BM_CoarseYawSearch)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

// The refined hull from all 240 views with the true motions, 5 mm; arg 0: the
// default (conservative footprints, no margin), 1: voxel centres, 2:
// conservative with 0.5 px, 3: the default with 4 missed views allowed.
void BM_CarveRefinedHull(benchmark::State& state) {
  const TurntableInput& t = Turntable();
  std::vector<std::vector<cv::Mat>> masks;
  std::vector<Rigid3d> motions;
  for (int j = 0; j < kNumFrames; ++j) {
    masks.push_back(t.frames[j].masks);
    motions.push_back(FrameMotion(j));
  }
  const std::vector<SilhouetteView> views =
      OrDie(RefinementViews(t.rig(), masks, motions), "views");
  VisualHullOptions options = TurntableShapeOptions().refinement;
  if (state.range(0) == 1) options.carving = CarvingMode::kVoxelCentre;
  if (state.range(0) == 2) options.conservative_margin_px = 0.5;
  if (state.range(0) == 3) {
    options.max_missed_views = 4;
    options.bounding_box = *OrDie(
        SilhouetteConeBoundingBox(views, 0, options.outside_image, options.world_limit_m), "box");
  }
  int64_t occupied = 0;
  for (auto _ : state) {
    const VisualHull hull = OrDie(CarveVisualHull(views, options), "carve");
    occupied = hull.num_occupied_voxels;
  }
  state.counters["views"] = static_cast<double>(views.size());
  state.counters["occupied_voxels"] = static_cast<double>(occupied);
}
BENCHMARK(BM_CarveRefinedHull)
    ->DenseRange(0, 3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

// The right elbow exercise of the modeling protocol (40 frames, the default
// ring), rendered once into the system's temporary folder and read back as the
// command line reads it.
const TurntableInput& ElbowExercise() {
  static const TurntableInput* input = [] {
    const std::string dir =
        (std::filesystem::temp_directory_path() / "sfsat_model_benchmark_elbow").string();
    std::filesystem::remove_all(dir);
    const Avatar avatar = OrDie(MakeProceduralAvatar(ProceduralAvatarParams()), "avatar");
    ProtocolMotionSpec spec;
    spec.exercise = "calib_right_elbow";
    const std::vector<SkeletonPose> poses =
        OrDie(GenerateProtocolMotion(spec, avatar.skeleton), "protocol");
    SequenceInfo info;
    info.scenario = "model_benchmark_elbow";
    SequenceRenderOptions render;
    render.contact_sheet_frame = -2;
    render.posed_mesh_every = 0;
    render.show_progress = false;
    OrDie(RenderSequence(avatar, MakeRingRig(RingRigOptions()), poses,
                         SkeletonPose::Rest(avatar.skeleton.num_joints()), info, dir, render),
          "render");
    const SequenceReader reader = OrDie(SequenceReader::Open(dir), "open");
    return new TurntableInput(OrDie(ReadTurntableInput(reader, {}, 2), "read"));
  }();
  return *input;
}

// The whole one-joint stage on the elbow exercise: 40 frames prepared, the
// rounds of base and forearm alignments, the joint solve (the stage that
// dominates the modeling of a subject: nine exercises).
void BM_EstimateOneJointElbow(benchmark::State& state) {
  const TurntableInput& input = ElbowExercise();
  OneJointOptions options;
  options.alignment.num_threads = 2;
  int rounds = 0;
  for (auto _ : state) {
    const OneJointResult r = OrDie(EstimateOneJoint(input, JointKind::kHinge, options), "joint");
    rounds = r.num_rounds;
    state.counters["prepare_s"] = r.prepare_time_s;
    state.counters["align_s"] = r.align_time_s;
  }
  state.counters["rounds"] = rounds;
}
BENCHMARK(BM_EstimateOneJointElbow)
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

}  // namespace
}  // namespace sfsat
