#include "core/camera/middlebury_io.h"

#include <Eigen/Dense>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/io/text_file.h"

namespace sfsat {
namespace {

std::string Where(const std::string& path, int line) {
  return path + ":" + std::to_string(line) + ": ";
}

}  // namespace

StatusOr<MiddleburyCalibration> ReadMiddleburyCalibration(const std::string& par_path,
                                                          int image_width, int image_height) {
  if (image_width <= 0 || image_height <= 0) {
    return Status::Error(par_path + ": image size must be positive, got " +
                         std::to_string(image_width) + "x" + std::to_string(image_height));
  }
  SFSAT_RETURN_IF_ERROR(CheckNotSpecialFile(par_path));
  std::ifstream in(par_path);
  if (!in) return Status::Error(par_path + ": cannot open file");
  std::string line;
  int line_number = 0;
  // First non-empty line: the image count.
  int count = -1;
  while (std::getline(in, line)) {
    ++line_number;
    std::istringstream s(line);
    std::string token;
    if (!(s >> token)) continue;
    std::string rest;
    char* end = nullptr;
    const long value = std::strtol(token.c_str(), &end, 10);
    if (*end != '\0' || value < 0 || (s >> rest)) {
      return Status::Error(Where(par_path, line_number) +
                           "expected the number of images on the first line, got '" + line + "'");
    }
    count = static_cast<int>(value);
    break;
  }
  if (count < 0) return Status::Error(par_path + ": file is empty (expected the number of images)");
  MiddleburyCalibration result;
  while (std::getline(in, line)) {
    ++line_number;
    std::istringstream s(line);
    std::vector<std::string> fields;
    std::string f;
    while (s >> f) fields.push_back(f);
    if (fields.empty()) continue;
    if (fields.size() != 22) {
      return Status::Error(Where(par_path, line_number) +
                           "expected 22 fields (image name + 21 numbers), got " +
                           std::to_string(fields.size()));
    }
    double v[21];
    for (int i = 0; i < 21; ++i) {
      const std::string& text = fields[i + 1];
      char* end = nullptr;
      v[i] = std::strtod(text.c_str(), &end);
      if (end == text.c_str() || *end != '\0' || !std::isfinite(v[i])) {
        return Status::Error(Where(par_path, line_number) + "field " + std::to_string(i + 2) +
                             ": expected a number, got '" + text + "'");
      }
    }
    Eigen::Matrix3d k, r;
    k << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
    r << v[9], v[10], v[11], v[12], v[13], v[14], v[15], v[16], v[17];
    const Eigen::Vector3d t(v[18], v[19], v[20]);
    if (k(2, 2) == 0) return Status::Error(Where(par_path, line_number) + "K: k33 is zero");
    k /= k(2, 2);
    if (k(1, 0) != 0 || k(2, 0) != 0 || k(2, 1) != 0) {
      return Status::Error(Where(par_path, line_number) +
                           "K: expected an upper-triangular matrix (k21 = k31 = k32 = 0)");
    }
    if (!(k(0, 0) > 0) || !(k(1, 1) > 0)) {
      return Status::Error(Where(par_path, line_number) + "K: expected positive focal lengths");
    }
    if (std::abs(k(0, 1)) > 1e-6 * k(0, 0)) {
      return Status::Error(Where(par_path, line_number) + "K: skew k12 = " + fields[2] +
                           " is not supported (expected 0)");
    }
    if ((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-4 ||
        r.determinant() <= 0) {
      return Status::Error(Where(par_path, line_number) +
                           "R: expected a rotation matrix (orthonormal, determinant +1)");
    }
    Camera camera;
    const std::string& name = fields[0];
    const size_t dot = name.find_last_of('.');
    camera.name = dot == std::string::npos ? name : name.substr(0, dot);
    camera.intrinsics.width = image_width;
    camera.intrinsics.height = image_height;
    camera.intrinsics.fx = k(0, 0);
    camera.intrinsics.fy = k(1, 1);
    camera.intrinsics.cx = k(0, 2);
    camera.intrinsics.cy = k(1, 2);
    // Re-orthonormalise through the quaternion (the file has ~1e-8 rounding).
    camera.cam_from_world = Rigid3d(Eigen::Quaterniond(r).normalized(), t);
    result.rig.cameras.push_back(camera);
    result.image_names.push_back(name);
  }
  if (static_cast<int>(result.rig.cameras.size()) != count) {
    return Status::Error(par_path + ": the first line announces " + std::to_string(count) +
                         " images but the file has " + std::to_string(result.rig.cameras.size()));
  }
  return result;
}

}  // namespace sfsat
