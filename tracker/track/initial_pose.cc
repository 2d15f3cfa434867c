#include "tracker/track/initial_pose.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

#include "tracker/align/point_visibility.h"

namespace sfsat {
namespace {

// The mean of the occupied voxels' centres; *count gets their number.
Eigen::Vector3d OccupiedCentroid(const VoxelGrid& grid, int64_t* count) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  *count = 0;
  for (int k = 0; k < grid.dims.z(); ++k) {
    for (int j = 0; j < grid.dims.y(); ++j) {
      for (int i = 0; i < grid.dims.x(); ++i) {
        if (!grid.Occupied(i, j, k)) continue;
        centroid += grid.Center(i, j, k);
        ++*count;
      }
    }
  }
  if (*count > 0) centroid /= static_cast<double>(*count);
  return centroid;
}

// The alignment's forward error of the points (world) with their colors in the
// frame's cameras, evaluated directly: sum over visible (point, camera) of
// tau d^2 and the squared color difference, as the options enable them.
double ForwardError(const ArticulatedAlignmentOptions& alignment, const FrameObservation& frame,
                    const std::vector<Eigen::Vector3d>& points,
                    const std::vector<Eigen::Vector3d>& colors) {
  const double tau = alignment.tau;
  double score = 0;
  for (const PreparedCamera& camera : frame.cameras) {
    const std::vector<uint8_t> visible =
        ComputePointVisibility(camera.camera, points, alignment.visibility);
    for (size_t i = 0; i < points.size(); ++i) {
      if (!visible[i]) continue;
      const std::optional<Eigen::Vector2d> uv = camera.camera.Project(points[i]);
      if (!uv) continue;
      double d = 0;
      camera.Distance((*uv)[0], (*uv)[1], &d);
      d = std::max(0.0, d - alignment.boundary_offset_px);
      if (alignment.use_silhouette) score += tau * d * d;
      if (alignment.use_color && camera.color_interpolator) {
        double rgb[3];
        camera.Color((*uv)[0], (*uv)[1], rgb);
        for (int c = 0; c < 3; ++c) score += std::pow(rgb[c] - colors[i][c], 2);
      }
    }
  }
  return score;
}

}  // namespace

std::vector<std::vector<double>> TorsoPoseHypotheses(const TrackingModel& tracking,
                                                     const TrackerOptions& options,
                                                     const TrackingFrame& frame, int count) {
  const ArticulatedModel& model = tracking.model;
  std::vector<double> state(tracking.chain.num_dof(), 0.0);
  int64_t voxels = 0;
  const Eigen::Vector3d hull_centroid = OccupiedCentroid(frame.hull.grid, &voxels);
  if (voxels == 0) return {state};
  // The model's solid centroid, approximated by the reference views' hull would be
  // best; the mean of surface points is close for a closed surface sampled evenly.
  Eigen::Vector3d model_centroid = Eigen::Vector3d::Zero();
  for (const ModelPoint& p : model.points) model_centroid += p.position_in_reference_m;
  model_centroid /= static_cast<double>(model.points.size());
  const Eigen::Vector3d pivot = model.torso_pivot_in_reference_m;

  // Score a yaw by the alignment's own forward error, evaluated directly.
  std::vector<Eigen::Vector3d> sample;
  std::vector<Eigen::Vector3d> sample_color;
  const size_t stride = std::max<size_t>(1, model.points.size() / 3000);
  for (size_t i = 0; i < model.points.size(); i += stride) {
    sample.push_back(model.points[i].position_in_reference_m);
    sample_color.push_back(model.points[i].color_rgb);
  }
  const int steps = options.initialisation.torso_search_yaw_steps;
  std::vector<double> scores(steps);
  std::vector<std::vector<double>> states(steps, state);
  for (int step = 0; step < steps; ++step) {
    const double yaw = 2.0 * M_PI * step / steps;
    const Eigen::Matrix3d rotation = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix();
    const Eigen::Vector3d t = hull_centroid - pivot - rotation * (model_centroid - pivot);
    std::vector<Eigen::Vector3d> moved;
    moved.reserve(sample.size());
    for (const Eigen::Vector3d& x : sample) moved.push_back(rotation * (x - pivot) + pivot + t);
    scores[step] = ForwardError(options.alignment, frame.observation, moved, sample_color);
    for (int c = 0; c < 3; ++c) {
      states[step][c] = yaw * Eigen::Vector3d::UnitZ()[c];
      states[step][3 + c] = t[c];
    }
  }
  // The best yaws, each at least 90 degrees from those already taken.
  std::vector<int> taken;
  while (static_cast<int>(taken.size()) < count) {
    int best = -1;
    for (int step = 0; step < steps; ++step) {
      const bool near = std::any_of(taken.begin(), taken.end(), [&](int k) {
        const int d = std::abs(step - k) % steps;
        return std::min(d, steps - d) * 360.0 / steps < 90.0;
      });
      if (!near && (best < 0 || scores[step] < scores[best])) best = step;
    }
    if (best < 0) break;
    taken.push_back(best);
  }
  std::vector<std::vector<double>> hypotheses;
  for (int k : taken) hypotheses.push_back(states[k]);
  return hypotheses;
}

std::vector<double> SearchTorsoPose(const TrackingModel& tracking, const TrackerOptions& options,
                                    const TrackingFrame& frame) {
  return TorsoPoseHypotheses(tracking, options, frame, 1).front();
}

std::vector<double> InitialPose(const TrackingModel& model, const TrackerOptions& options,
                                const TrackingFrame& frame) {
  if (options.initialisation.state) return *options.initialisation.state;
  if (options.initialisation.torso_search) return SearchTorsoPose(model, options, frame);
  return std::vector<double>(model.chain.num_dof(), 0.0);
}

}  // namespace sfsat
