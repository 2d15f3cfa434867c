#include "tracker/model/turntable_alignment.h"

#include <chrono>
#include <cmath>
#include <future>
#include <mutex>

#include "core/geometry/rotation.h"
#include "core/io/option_fields.h"

namespace sfsat {
namespace {

using Clock = std::chrono::steady_clock;
double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The constant-velocity prediction of frame j from frames j-1 and j-2.
Rigid3d PredictMotion(const std::vector<TurntableFrameMotion>& frames, bool constant_velocity) {
  const Rigid3d& last = frames.back().direct_frame_from_reference;
  if (!constant_velocity || frames.size() < 2) return last;
  const Rigid3d& before = frames[frames.size() - 2].direct_frame_from_reference;
  return last * before.Inverse() * last;
}

TurntableFrameMotion FrameRecord(const RigidFrame& frame) {
  TurntableFrameMotion record;
  record.frame = frame.frame;
  record.num_hull_voxels = frame.sfs.hull.num_occupied_voxels;
  record.num_csps = frame.num_csps_found;
  record.num_points = static_cast<int>(frame.points.size());
  record.prepare_time_s = frame.sfs.total_time_s;
  record.csps = frame.sfs.csps.points;
  return record;
}

// Solves the pose graph and fills the report; the motions become the solution.
Status CloseLoop(const TurntableAlignmentOptions& options, TurntableAlignment* result) {
  const LoopClosureOptions& loop = options.loop_closure;
  const int n = static_cast<int>(result->frames.size());
  const Eigen::Vector3d& centre = result->reference_centroid_m;
  std::vector<Rigid3d> poses;
  for (const TurntableFrameMotion& f : result->frames)
    poses.push_back(f.direct_frame_from_reference);
  const auto edge_of = [&](int from, int to, const Rigid3d& z) {
    RelativePoseEdge e;
    e.from = from;
    e.to = to;
    e.to_from_from = z;
    e.rotation_sigma_rad = DegToRad(loop.rotation_sigma_deg);
    e.translation_sigma_m = loop.translation_sigma_mm * 1e-3;
    return e;
  };
  std::vector<RelativePoseEdge> edges;
  for (int j = 1; j < n; ++j) edges.push_back(edge_of(0, j, poses[j]));
  for (const TurntableEdge& e : result->neighbour_edges) {
    edges.push_back(edge_of(e.from, e.to, e.to_from_from));
  }
  edges.push_back(
      edge_of(result->loop_edge->from, result->loop_edge->to, result->loop_edge->to_from_from));

  LoopClosureReport& report = result->loop_closure;
  report.num_edges = static_cast<int>(edges.size());
  // The cycle reference -> frame 1 -> ... -> last -> reference of measured edges.
  Rigid3d cycle = poses[result->neighbour_edges.empty() ? n - 1 : 1];
  for (const TurntableEdge& e : result->neighbour_edges) cycle = e.to_from_from * cycle;
  cycle = result->loop_edge->to_from_from * cycle;
  const Rigid3d centred =
      Rigid3d::FromTranslation(-centre) * cycle * Rigid3d::FromTranslation(centre);
  report.loop_rotation_deg_before = RadToDeg(AngleAxisFromQuaternion(centred.rotation).norm());
  report.loop_translation_mm_before = centred.translation.norm() * 1e3;
  const auto edge_errors = [&](double* rms_rotation_deg, double* rms_translation_mm,
                               double* max_rotation_deg, double* max_translation_mm) {
    double r2 = 0, t2 = 0;
    for (const RelativePoseEdge& e : edges) {
      const RelativePoseError error = EdgeError(e, poses, centre);
      const double r = RadToDeg(error.rotation_rad), t = error.translation_m * 1e3;
      r2 += r * r;
      t2 += t * t;
      if (max_rotation_deg && r > *max_rotation_deg) {
        *max_rotation_deg = r;
        report.worst_edge_from_frame = result->frames[e.from].frame;
        report.worst_edge_to_frame = result->frames[e.to].frame;
      }
      if (max_translation_mm) *max_translation_mm = std::max(*max_translation_mm, t);
    }
    *rms_rotation_deg = std::sqrt(r2 / edges.size());
    *rms_translation_mm = std::sqrt(t2 / edges.size());
  };
  edge_errors(&report.rms_edge_rotation_deg_before, &report.rms_edge_translation_mm_before, nullptr,
              nullptr);
  SFSAT_ASSIGN_OR_RETURN(report.solver, SolvePoseGraph(edges, centre, loop.solver, &poses));
  edge_errors(&report.rms_edge_rotation_deg_after, &report.rms_edge_translation_mm_after,
              &report.max_edge_rotation_deg_after, &report.max_edge_translation_mm_after);
  report.applied = true;
  for (int j = 0; j < n; ++j) result->frames[j].frame_from_reference = poses[j];
  return Status::Ok();
}

}  // namespace

Status LoopClosureOptions::Check() const {
  if (!(rotation_sigma_deg > 0)) return Status::Error("rotation_sigma_deg: expected > 0");
  if (!(translation_sigma_mm > 0)) return Status::Error("translation_sigma_mm: expected > 0");
  return solver.Check().WithContext("solver");
}

Status TurntableAlignmentOptions::Check() const {
  SFSAT_RETURN_IF_ERROR(alignment.Check().WithContext("alignment"));
  SFSAT_RETURN_IF_ERROR(coarse_search.Check().WithContext("coarse_search"));
  return loop_closure.Check().WithContext("loop_closure");
}

StatusOr<TurntableAlignment> AlignTurntable(int num_frames, const RigidFramePreparer& prepare,
                                            const TurntableAlignmentOptions& options,
                                            const AlignmentProgress& progress) {
  SFSAT_RETURN_IF_ERROR(options.Check().WithContext("turntable alignment options"));
  if (num_frames < 2) {
    return Status::Error("a turntable sequence needs at least 2 frames, got " +
                         std::to_string(num_frames));
  }
  const auto start = Clock::now();
  TurntableAlignment result;
  // Packed images of dropped frames, handed to the frames prepared next.
  std::mutex pool_mutex;
  std::vector<std::vector<PackedCameraImage>> pool;
  const auto prepare_reusing = [&](int index) {
    std::vector<PackedCameraImage> buffers;
    {
      std::lock_guard<std::mutex> lock(pool_mutex);
      if (!pool.empty()) {
        buffers = std::move(pool.back());
        pool.pop_back();
      }
    }
    return prepare(index, &buffers);
  };
  const auto launch = [&](int index) {
    return std::async(options.prepare_ahead ? std::launch::async : std::launch::deferred,
                      prepare_reusing, index);
  };
  SFSAT_ASSIGN_OR_RETURN(const RigidFrame reference, prepare_reusing(0));
  result.reference_centroid_m = reference.hull_centroid_m;
  result.frames.push_back(FrameRecord(reference));
  result.prepare_time_s += reference.sfs.total_time_s;
  std::future<StatusOr<RigidFrame>> next = launch(1);
  std::optional<RigidFrame> previous;
  const bool neighbours = options.loop_closure.enabled && options.loop_closure.neighbour_edges;
  for (int j = 1; j < num_frames; ++j) {
    StatusOr<RigidFrame> current = next.get();
    if (!current.ok()) return current.status();
    if (j + 1 < num_frames) next = launch(j + 1);
    result.prepare_time_s += current->sfs.total_time_s;
    TurntableFrameMotion record = FrameRecord(*current);

    Rigid3d motion = PredictMotion(result.frames, options.constant_velocity);
    if (j == 1 && options.coarse_search.enabled) {
      SFSAT_ASSIGN_OR_RETURN(result.coarse_search, SearchYaw(reference, *current, options.alignment,
                                                             options.coarse_search));
      motion = result.coarse_search->frame_from_reference;
      result.align_time_s += result.coarse_search->time_s;
    }
    SFSAT_ASSIGN_OR_RETURN(record.alignment,
                           AlignToReferenceFrame(reference, *current, options.alignment, &motion));
    result.align_time_s += record.alignment.time_s;
    record.direct_frame_from_reference = motion;
    record.frame_from_reference = motion;
    if (neighbours && previous) {
      TurntableEdge edge;
      edge.from = j - 1;
      edge.to = j;
      edge.to_from_from = motion * result.frames.back().direct_frame_from_reference.Inverse();
      SFSAT_ASSIGN_OR_RETURN(
          edge.alignment,
          AlignToReferenceFrame(*previous, *current, options.alignment, &edge.to_from_from));
      result.align_time_s += edge.alignment.time_s;
      result.neighbour_edges.push_back(edge);
    }
    result.frames.push_back(std::move(record));
    if (previous) {
      std::lock_guard<std::mutex> lock(pool_mutex);
      pool.push_back(std::move(previous->packed));
    }
    previous = std::move(*current);
    if (progress) progress(j + 1, num_frames);
  }
  if (options.loop_closure.enabled) {
    TurntableEdge edge;
    edge.from = num_frames - 1;
    edge.to = 0;
    edge.to_from_from = result.frames.back().direct_frame_from_reference.Inverse();
    SFSAT_ASSIGN_OR_RETURN(
        edge.alignment,
        AlignToReferenceFrame(*previous, reference, options.alignment, &edge.to_from_from));
    result.align_time_s += edge.alignment.time_s;
    result.loop_edge = edge;
    SFSAT_RETURN_IF_ERROR(CloseLoop(options, &result).WithContext("loop closure"));
  }
  result.total_time_s = SecondsSince(start);
  return result;
}

}  // namespace sfsat
