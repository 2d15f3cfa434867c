#include "renderer/noise/sensor_noise.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace sfsat {
namespace {

// Independent random streams per effect, so enabling one effect never changes
// the random numbers another one sees.
enum Stream : uint64_t {
  kBoundaryStream = 1,
  kHoleStream = 2,
  kBlobStream = 3,
  kImageStream = 4,
  kGainStream = 5,
  kCalibrationStream = 6,
};

uint64_t SplitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

uint64_t StreamSeed(uint64_t seed, Stream stream, int camera, int frame) {
  uint64_t h = SplitMix64(seed);
  h = SplitMix64(h ^ stream);
  h = SplitMix64(h ^ static_cast<uint64_t>(static_cast<uint32_t>(camera)));
  h = SplitMix64(h ^ static_cast<uint64_t>(static_cast<uint32_t>(frame)));
  return h;
}

// Small portable generator (SplitMix64 sequence): same numbers on every
// platform and standard library, unlike std::*_distribution.
class Random {
 public:
  explicit Random(uint64_t state) : state_(state) {}
  uint64_t Next() {
    state_ += 0x9e3779b97f4a7c15ull;
    uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double Uniform() { return (Next() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  double Gaussian() {                   // Box-Muller
    const double u1 = 1.0 - Uniform();  // (0, 1]
    const double u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  int Poisson(double mean) {  // Knuth; means here are small
    const double limit = std::exp(-mean);
    int k = 0;
    double p = Uniform();
    while (p > limit && k < 1000) {
      ++k;
      p *= Uniform();
    }
    return k;
  }

 private:
  uint64_t state_;
};

// Signed distance to the mask boundary (positive inside, boundary halfway
// between a foreground and a background pixel), then threshold after adding a
// smooth offset field: the boundary moves along its normal by the field value.
void MoveBoundary(const NoiseProfile& p, uint64_t seed, int camera, int frame, cv::Mat* mask) {
  const int w = mask->cols, h = mask->rows;
  const int fg = cv::countNonZero(*mask);
  if (fg == 0 || fg == w * h) return;
  Random random(StreamSeed(seed, kBoundaryStream, camera, frame));
  // Smooth field: iid Gaussians on a coarse grid, bicubic upsampling, then
  // rescaled to the requested standard deviation.
  const double spacing = p.boundary_noise_correlation_px;
  const int gw = std::max(2, static_cast<int>(std::ceil(w / spacing)) + 1);
  const int gh = std::max(2, static_cast<int>(std::ceil(h / spacing)) + 1);
  cv::Mat coarse(gh, gw, CV_32F);
  for (int y = 0; y < gh; ++y) {
    for (int x = 0; x < gw; ++x) coarse.at<float>(y, x) = static_cast<float>(random.Gaussian());
  }
  cv::Mat field;
  cv::resize(coarse, field, cv::Size(w, h), 0, 0, cv::INTER_CUBIC);
  cv::Scalar mean, stddev;
  cv::meanStdDev(field, mean, stddev);
  const double scale = stddev[0] > 1e-9 ? p.boundary_noise_sigma_px / stddev[0] : 0.0;
  field = (field - mean[0]) * scale;

  cv::Mat inverted, dist_in, dist_out;
  cv::distanceTransform(*mask, dist_in, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  cv::bitwise_not(*mask, inverted);
  cv::distanceTransform(inverted, dist_out, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  for (int y = 0; y < h; ++y) {
    uint8_t* m = mask->ptr<uint8_t>(y);
    const float* din = dist_in.ptr<float>(y);
    const float* dout = dist_out.ptr<float>(y);
    const float* f = field.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      const float signed_dist = m[x] ? din[x] - 0.5f : 0.5f - dout[x];
      m[x] = signed_dist + f[x] > 0.0f ? 255 : 0;
    }
  }
}

void DrawRandomEllipse(const NoiseProfile& p, Random* random, cv::Point2d centre, uint8_t value,
                       cv::Mat* mask) {
  constexpr int kShift = 4;  // sub-pixel precision of cv::ellipse
  constexpr double kScale = 1 << kShift;
  const double a = random->Uniform(p.hole_blob_min_radius_px, p.hole_blob_max_radius_px);
  const double b = random->Uniform(p.hole_blob_min_radius_px, p.hole_blob_max_radius_px);
  const double angle_deg = random->Uniform(0.0, 180.0);
  cv::ellipse(*mask, cv::Point(cvRound(centre.x * kScale), cvRound(centre.y * kScale)),
              cv::Size(cvRound(a * kScale), cvRound(b * kScale)), angle_deg, 0, 360,
              cv::Scalar(value), cv::FILLED, cv::LINE_8, kShift);
}

void AddHolesAndBlobs(const NoiseProfile& p, uint64_t seed, int camera, int frame, cv::Mat* mask) {
  const cv::Rect box = cv::boundingRect(*mask);
  if (box.area() == 0) return;
  // Drawn from the silhouette as it was before any hole or blob.
  const cv::Mat original = mask->clone();
  if (p.holes_per_image > 0.0) {
    Random random(StreamSeed(seed, kHoleStream, camera, frame));
    const int holes = random.Poisson(p.holes_per_image);
    for (int i = 0; i < holes; ++i) {
      // Rejection sampling of a foreground pixel inside the bounding box.
      for (int attempt = 0; attempt < 64; ++attempt) {
        const double x = random.Uniform(box.x, box.x + box.width);
        const double y = random.Uniform(box.y, box.y + box.height);
        if (original.at<uint8_t>(static_cast<int>(y), static_cast<int>(x))) {
          DrawRandomEllipse(p, &random, cv::Point2d(x, y), 0, mask);
          break;
        }
      }
    }
  }
  if (p.blobs_per_image > 0.0) {
    Random random(StreamSeed(seed, kBlobStream, camera, frame));
    const int blobs = random.Poisson(p.blobs_per_image);
    const double mx = p.blob_margin_fraction * box.width;
    const double my = p.blob_margin_fraction * box.height;
    for (int i = 0; i < blobs; ++i) {
      const double x = random.Uniform(box.x - mx, box.x + box.width + mx);
      const double y = random.Uniform(box.y - my, box.y + box.height + my);
      DrawRandomEllipse(p, &random, cv::Point2d(x, y), 255, mask);
    }
  }
}

Status NonNegative(double value, const char* field) {
  if (!(value >= 0.0) || !std::isfinite(value)) {
    return Status::Error(std::string("NoiseProfile.") + field +
                         ": expected a finite value >= 0, got " + std::to_string(value));
  }
  return Status::Ok();
}

}  // namespace

bool NoiseProfile::IsClean() const {
  return boundary_noise_sigma_px == 0.0 && holes_per_image == 0.0 && blobs_per_image == 0.0 &&
         image_noise_sigma == 0.0 && color_gain_range == 0.0 &&
         calibration_rotation_error_px == 0.0 && calibration_translation_error_px == 0.0;
}

Status NoiseProfile::Check() const {
  SFSAT_RETURN_IF_ERROR(NonNegative(boundary_noise_sigma_px, "boundary_noise_sigma_px"));
  SFSAT_RETURN_IF_ERROR(NonNegative(holes_per_image, "holes_per_image"));
  SFSAT_RETURN_IF_ERROR(NonNegative(blobs_per_image, "blobs_per_image"));
  SFSAT_RETURN_IF_ERROR(NonNegative(blob_margin_fraction, "blob_margin_fraction"));
  SFSAT_RETURN_IF_ERROR(NonNegative(image_noise_sigma, "image_noise_sigma"));
  SFSAT_RETURN_IF_ERROR(
      NonNegative(calibration_rotation_error_px, "calibration_rotation_error_px"));
  SFSAT_RETURN_IF_ERROR(
      NonNegative(calibration_translation_error_px, "calibration_translation_error_px"));
  if (!(boundary_noise_correlation_px > 0.0) || !std::isfinite(boundary_noise_correlation_px)) {
    return Status::Error("NoiseProfile.boundary_noise_correlation_px: expected a value > 0");
  }
  if (!(hole_blob_min_radius_px > 0.0) || !(hole_blob_max_radius_px >= hole_blob_min_radius_px) ||
      !std::isfinite(hole_blob_max_radius_px)) {
    return Status::Error(
        "NoiseProfile.hole_blob_min_radius_px/hole_blob_max_radius_px: expected 0 < min <= max");
  }
  if (!(color_gain_range >= 0.0 && color_gain_range < 1.0)) {
    return Status::Error("NoiseProfile.color_gain_range: expected a value in [0, 1), got " +
                         std::to_string(color_gain_range));
  }
  if (!(calibration_reference_depth_m > 0.0) || !std::isfinite(calibration_reference_depth_m)) {
    return Status::Error("NoiseProfile.calibration_reference_depth_m: expected a value > 0");
  }
  return Status::Ok();
}

StatusOr<NoiseProfile> NoiseProfileByName(const std::string& name) {
  NoiseProfile p;
  p.name = name;
  if (name == "clean") return p;
  if (name == "realistic") {
    p.boundary_noise_sigma_px = 1.0;
    p.boundary_noise_correlation_px = 8.0;
    p.holes_per_image = 2.0;
    p.blobs_per_image = 2.0;
    p.hole_blob_min_radius_px = 1.0;
    p.hole_blob_max_radius_px = 3.0;
    p.image_noise_sigma = 2.0;
    p.color_gain_range = 0.05;
    // About 0.5 px combined (sqrt(0.4^2 + 0.3^2)).
    p.calibration_rotation_error_px = 0.4;
    p.calibration_translation_error_px = 0.3;
    return p;
  }
  if (name == "harsh") {
    p.boundary_noise_sigma_px = 2.5;
    p.boundary_noise_correlation_px = 6.0;
    p.holes_per_image = 6.0;
    p.blobs_per_image = 6.0;
    p.hole_blob_min_radius_px = 2.0;
    p.hole_blob_max_radius_px = 6.0;
    p.image_noise_sigma = 6.0;
    p.color_gain_range = 0.15;
    // 2 px combined.
    p.calibration_rotation_error_px = 1.6;
    p.calibration_translation_error_px = 1.2;
    return p;
  }
  return Status::Error("unknown noise profile '" + name +
                       "': expected 'clean', 'realistic' or 'harsh'");
}

void ApplySilhouetteNoise(const NoiseProfile& profile, uint64_t seed, int camera, int frame,
                          cv::Mat* mask) {
  CV_Assert(mask != nullptr && mask->type() == CV_8UC1);
  if (profile.boundary_noise_sigma_px > 0.0) MoveBoundary(profile, seed, camera, frame, mask);
  if (profile.holes_per_image > 0.0 || profile.blobs_per_image > 0.0) {
    AddHolesAndBlobs(profile, seed, camera, frame, mask);
  }
}

void ApplyImageNoise(const NoiseProfile& profile, uint64_t seed, int camera, int frame,
                     cv::Mat* color_bgr) {
  CV_Assert(color_bgr != nullptr && color_bgr->type() == CV_8UC3);
  if (profile.image_noise_sigma == 0.0 && profile.color_gain_range == 0.0) return;
  cv::Scalar gain(1.0, 1.0, 1.0);
  if (profile.color_gain_range > 0.0) {
    Random random(StreamSeed(seed, kGainStream, camera, 0));  // per camera, all frames
    for (int c = 0; c < 3; ++c) {
      gain[c] = random.Uniform(1.0 - profile.color_gain_range, 1.0 + profile.color_gain_range);
    }
  }
  cv::Mat work;
  color_bgr->convertTo(work, CV_32FC3);
  cv::multiply(work, gain, work);
  if (profile.image_noise_sigma > 0.0) {
    cv::Mat noise(work.size(), CV_32FC3);
    // cv::RNG is a sequential multiply-with-carry generator: deterministic for a
    // given state.
    cv::RNG rng(StreamSeed(seed, kImageStream, camera, frame));
    rng.fill(noise, cv::RNG::NORMAL, 0.0, profile.image_noise_sigma);
    work += noise;
  }
  work.convertTo(*color_bgr, CV_8UC3);  // rounds and saturates
}

CameraRig PerturbCalibration(const NoiseProfile& profile, uint64_t seed, const CameraRig& exact) {
  CameraRig rig = exact;
  if (profile.calibration_rotation_error_px == 0.0 &&
      profile.calibration_translation_error_px == 0.0) {
    return rig;
  }
  for (int i = 0; i < rig.size(); ++i) {
    Camera& camera = rig.cameras[i];
    Random random(StreamSeed(seed, kCalibrationStream, i, 0));
    const double f = 0.5 * (camera.intrinsics.fx + camera.intrinsics.fy);
    if (!(f > 0.0)) continue;
    const double rotation_angle = profile.calibration_rotation_error_px / f;
    const double rotation_dir = random.Uniform(0.0, 2.0 * M_PI);
    const double shift_m =
        profile.calibration_translation_error_px * profile.calibration_reference_depth_m / f;
    const double shift_dir = random.Uniform(0.0, 2.0 * M_PI);
    // Rotation about an axis in the image plane, applied in the camera frame
    // (about the camera centre); centre shifted within the image plane.
    const Eigen::Vector3d axis_in_cam(std::cos(rotation_dir), std::sin(rotation_dir), 0.0);
    const Eigen::Quaterniond delta(Eigen::AngleAxisd(rotation_angle, axis_in_cam));
    const Eigen::Quaterniond world_from_cam_rotation = camera.cam_from_world.rotation.conjugate();
    const Eigen::Vector3d centre_in_world =
        camera.CenterInWorld() +
        world_from_cam_rotation *
            (shift_m * Eigen::Vector3d(std::cos(shift_dir), std::sin(shift_dir), 0.0));
    const Eigen::Quaterniond rotation = (delta * camera.cam_from_world.rotation).normalized();
    camera.cam_from_world = Rigid3d(rotation, -(rotation * centre_in_world));
  }
  return rig;
}

}  // namespace sfsat
