#include "core/camera/calibration_io.h"

#include <cctype>
#include <cmath>
#include <opencv2/core.hpp>
#include <set>

#include "core/geometry/rotation.h"
#include "core/io/text_file.h"
#include "core/io/yaml_keys.h"

namespace sfsat {
namespace {

cv::Mat EigenToMat(const Eigen::MatrixXd& m) {
  cv::Mat out(static_cast<int>(m.rows()), static_cast<int>(m.cols()), CV_64F);
  for (int r = 0; r < m.rows(); ++r) {
    for (int c = 0; c < m.cols(); ++c) out.at<double>(r, c) = m(r, c);
  }
  return out;
}

// Opens an EasyMocap calibration file for writing and writes its camera names.
Status OpenForWriting(const std::string& path, const CameraRig& rig, cv::FileStorage* fs) {
  if (!fs->open(path, cv::FileStorage::WRITE)) {
    return Status::Error(path + ": cannot open for writing");
  }
  *fs << "names"
      << "[";
  for (const Camera& camera : rig.cameras) *fs << camera.name;
  *fs << "]";
  return Status::Ok();
}

Status WriteIntrinsics(const std::string& path, const CameraRig& rig) {
  cv::FileStorage fs;
  SFSAT_RETURN_IF_ERROR(OpenForWriting(path, rig, &fs));
  for (const Camera& camera : rig.cameras) {
    const CameraIntrinsics& c = camera.intrinsics;
    fs << "K_" + camera.name << EigenToMat(c.K());
    Eigen::Matrix<double, 1, 5> dist;
    dist << c.k1, c.k2, c.p1, c.p2, c.k3;
    fs << "dist_" + camera.name << EigenToMat(dist);
    fs << "W_" + camera.name << c.width;
    fs << "H_" + camera.name << c.height;
  }
  fs.release();
  return Status::Ok();
}

Status WriteExtrinsics(const std::string& path, const CameraRig& rig) {
  cv::FileStorage fs;
  SFSAT_RETURN_IF_ERROR(OpenForWriting(path, rig, &fs));
  for (const Camera& camera : rig.cameras) {
    const Eigen::Vector3d rodrigues = AngleAxisFromQuaternion(camera.cam_from_world.rotation);
    fs << "R_" + camera.name << EigenToMat(rodrigues);
    fs << "Rot_" + camera.name << EigenToMat(camera.cam_from_world.RotationMatrix());
    fs << "T_" + camera.name << EigenToMat(camera.cam_from_world.translation);
  }
  fs.release();
  return Status::Ok();
}

Status CheckRigForWriting(const CameraRig& rig) {
  std::set<std::string> seen;
  for (const Camera& camera : rig.cameras) {
    if (camera.name.empty()) return Status::Error("calibration: camera with an empty name");
    for (char ch : camera.name) {
      const bool ok = std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-';
      if (!ok) {
        return Status::Error("calibration: camera name '" + camera.name +
                             "' must contain only letters, digits, '_' and '-' (it becomes a "
                             "YAML key)");
      }
    }
    if (!seen.insert(camera.name).second) {
      return Status::Error("calibration: duplicate camera name '" + camera.name + "'");
    }
  }
  return Status::Ok();
}

// Opens a FileStorage for reading; malformed YAML makes OpenCV throw, which we
// turn into an error naming the file.
Status OpenForReading(const std::string& path, cv::FileStorage* fs) {
  try {
    if (!fs->open(path, cv::FileStorage::READ) || !fs->isOpened()) {
      return Status::Error(path + ": cannot open (missing or unreadable file)");
    }
  } catch (const cv::Exception& e) {
    return Status::Error(path + ": malformed OpenCV FileStorage YAML: " + e.msg);
  }
  // OpenCV keeps one of two values given for a key; sfsat refuses the file. The
  // "%YAML:1.0" line OpenCV writes first is its own spelling of a directive.
  SFSAT_ASSIGN_OR_RETURN(std::string text, ReadTextFile(path));
  if (text.rfind("%YAML:", 0) == 0) text.erase(0, text.find('\n'));
  return CheckYamlKeysUnique(text, path);
}

StatusOr<std::vector<std::string>> ReadNames(const std::string& path, const cv::FileStorage& fs) {
  const cv::FileNode node = fs["names"];
  if (node.empty() || node.isNone()) {
    return Status::Error(path + ": field 'names': missing (expected a list of camera names)");
  }
  if (!node.isSeq()) return Status::Error(path + ": field 'names': expected a list of strings");
  std::vector<std::string> names;
  std::set<std::string> seen;
  for (cv::FileNodeIterator it = node.begin(); it != node.end(); ++it) {
    const cv::FileNode item = *it;
    if (!item.isString()) {
      return Status::Error(path + ": field 'names': expected a list of strings");
    }
    const std::string name = item.string();
    if (name.empty()) return Status::Error(path + ": field 'names': empty camera name");
    if (!seen.insert(name).second) {
      return Status::Error(path + ": field 'names': duplicate camera name '" + name + "'");
    }
    names.push_back(name);
  }
  if (names.empty()) return Status::Error(path + ": field 'names': no cameras listed");
  return names;
}

// Reads a matrix field; accepts rows x cols (or, when allow_transpose, cols x rows).
StatusOr<Eigen::MatrixXd> ReadMatrix(const std::string& path, const cv::FileStorage& fs,
                                     const std::string& key, int rows, int cols,
                                     bool allow_transpose = false) {
  const std::string where = path + ": field '" + key + "'";
  const std::string expected = std::to_string(rows) + "x" + std::to_string(cols) + " matrix";
  const cv::FileNode node = fs[key];
  if (node.empty() || node.isNone()) {
    return Status::Error(where + ": missing (expected a " + expected + ")");
  }
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception& e) {
    return Status::Error(where + ": expected a " + expected + " (" + e.msg + ")");
  }
  if (m.empty() || m.channels() != 1) {
    return Status::Error(where + ": expected a " + expected + " (an opencv-matrix)");
  }
  bool transpose = false;
  if (m.rows != rows || m.cols != cols) {
    if (allow_transpose && m.rows == cols && m.cols == rows) {
      transpose = true;
    } else {
      return Status::Error(where + ": expected a " + expected + ", got " + std::to_string(m.rows) +
                           "x" + std::to_string(m.cols));
    }
  }
  cv::Mat md;
  m.convertTo(md, CV_64F);
  if (transpose) md = md.t();
  Eigen::MatrixXd out(rows, cols);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      out(r, c) = md.at<double>(r, c);
      if (!std::isfinite(out(r, c))) {
        return Status::Error(where + ": non-finite value at (" + std::to_string(r) + ", " +
                             std::to_string(c) + ")");
      }
    }
  }
  return out;
}

// Optional integer (W_/H_ are sfsat additions; EasyMocap's own files lack them).
StatusOr<int> ReadOptionalSize(const std::string& path, const cv::FileStorage& fs,
                               const std::string& key) {
  const cv::FileNode node = fs[key];
  if (node.empty() || node.isNone()) return 0;
  if (!node.isInt()) {
    return Status::Error(path + ": field '" + key + "': expected a positive integer (pixels)");
  }
  const int value = static_cast<int>(node);
  if (value < 1) {
    return Status::Error(path + ": field '" + key + "': expected a positive integer (pixels)");
  }
  return value;
}

Status ReadIntrinsics(const std::string& path, const cv::FileStorage& fs, const std::string& name,
                      CameraIntrinsics* c) {
  SFSAT_ASSIGN_OR_RETURN(const Eigen::MatrixXd k, ReadMatrix(path, fs, "K_" + name, 3, 3));
  const std::string where = path + ": field 'K_" + name + "'";
  if (std::abs(k(0, 1)) > 1e-9 || std::abs(k(1, 0)) > 1e-9 || std::abs(k(2, 0)) > 1e-9 ||
      std::abs(k(2, 1)) > 1e-9 || std::abs(k(2, 2) - 1.0) > 1e-9) {
    return Status::Error(where +
                         ": expected [fx 0 cx; 0 fy cy; 0 0 1] (skew and a last row other "
                         "than 0 0 1 are not supported)");
  }
  if (!(k(0, 0) > 0.0) || !(k(1, 1) > 0.0)) {
    return Status::Error(where + ": focal lengths fx, fy must be positive");
  }
  c->fx = k(0, 0);
  c->fy = k(1, 1);
  c->cx = k(0, 2);
  c->cy = k(1, 2);
  SFSAT_ASSIGN_OR_RETURN(const Eigen::MatrixXd dist,
                         ReadMatrix(path, fs, "dist_" + name, 1, 5, /*allow_transpose=*/true));
  c->k1 = dist(0, 0);
  c->k2 = dist(0, 1);
  c->p1 = dist(0, 2);
  c->p2 = dist(0, 3);
  c->k3 = dist(0, 4);
  SFSAT_ASSIGN_OR_RETURN(c->width, ReadOptionalSize(path, fs, "W_" + name));
  SFSAT_ASSIGN_OR_RETURN(c->height, ReadOptionalSize(path, fs, "H_" + name));
  if ((c->width == 0) != (c->height == 0)) {
    return Status::Error(path + ": fields 'W_" + name + "' and 'H_" + name +
                         "': give both image width and height or neither");
  }
  return Status::Ok();
}

Status ReadExtrinsics(const std::string& path, const cv::FileStorage& fs, const std::string& name,
                      Rigid3d* cam_from_world) {
  const bool has_rot = !fs["Rot_" + name].empty() && !fs["Rot_" + name].isNone();
  const bool has_r = !fs["R_" + name].empty() && !fs["R_" + name].isNone();
  Eigen::Quaterniond rotation;
  if (has_rot) {
    SFSAT_ASSIGN_OR_RETURN(const Eigen::MatrixXd rot, ReadMatrix(path, fs, "Rot_" + name, 3, 3));
    const Eigen::Matrix3d r = rot;
    const double orthogonality = (r.transpose() * r - Eigen::Matrix3d::Identity()).norm();
    if (orthogonality > 1e-6 || std::abs(r.determinant() - 1.0) > 1e-6) {
      return Status::Error(
          path + ": field 'Rot_" + name + "': not a rotation matrix (|R^T R - I| = " +
          std::to_string(orthogonality) + ", det = " + std::to_string(r.determinant()) + ")");
    }
    rotation = Eigen::Quaterniond(r).normalized();
    if (has_r) {
      SFSAT_ASSIGN_OR_RETURN(const Eigen::MatrixXd aa,
                             ReadMatrix(path, fs, "R_" + name, 3, 1, /*allow_transpose=*/true));
      const Eigen::Quaterniond from_r = QuaternionFromAngleAxis(Eigen::Vector3d(aa));
      const double disagreement = GeodesicAngleRad(rotation, from_r);
      if (disagreement > 1e-5) {
        return Status::Error(path + ": fields 'R_" + name + "' and 'Rot_" + name +
                             "' disagree by " + std::to_string(RadToDeg(disagreement)) + " deg");
      }
    }
  } else if (has_r) {
    SFSAT_ASSIGN_OR_RETURN(const Eigen::MatrixXd aa,
                           ReadMatrix(path, fs, "R_" + name, 3, 1, /*allow_transpose=*/true));
    rotation = QuaternionFromAngleAxis(Eigen::Vector3d(aa));
  } else {
    return Status::Error(path + ": field 'Rot_" + name + "' (or 'R_" + name +
                         "'): missing for camera '" + name + "'");
  }
  SFSAT_ASSIGN_OR_RETURN(const Eigen::MatrixXd t,
                         ReadMatrix(path, fs, "T_" + name, 3, 1, /*allow_transpose=*/true));
  *cam_from_world = Rigid3d(rotation, Eigen::Vector3d(t));
  return Status::Ok();
}

}  // namespace

Status WriteEasyMocapCalibration(const std::string& intri_path, const std::string& extri_path,
                                 const CameraRig& rig) {
  SFSAT_RETURN_IF_ERROR(CheckRigForWriting(rig));
  try {
    SFSAT_RETURN_IF_ERROR(WriteIntrinsics(intri_path, rig));
    SFSAT_RETURN_IF_ERROR(WriteExtrinsics(extri_path, rig));
  } catch (const cv::Exception& e) {
    return Status::Error("writing calibration " + intri_path + " / " + extri_path + ": " + e.msg);
  }
  return Status::Ok();
}

StatusOr<CameraRig> ReadEasyMocapCalibration(const std::string& intri_path,
                                             const std::string& extri_path) {
  try {
    cv::FileStorage intri, extri;
    SFSAT_RETURN_IF_ERROR(OpenForReading(intri_path, &intri));
    SFSAT_RETURN_IF_ERROR(OpenForReading(extri_path, &extri));
    SFSAT_ASSIGN_OR_RETURN(const std::vector<std::string> names, ReadNames(intri_path, intri));
    SFSAT_ASSIGN_OR_RETURN(const std::vector<std::string> extri_names,
                           ReadNames(extri_path, extri));
    for (const std::string& name : names) {
      bool found = false;
      for (const std::string& other : extri_names) found = found || other == name;
      if (!found) {
        return Status::Error(extri_path + ": field 'names': camera '" + name + "' of " +
                             intri_path + " is missing");
      }
    }
    CameraRig rig;
    for (const std::string& name : names) {
      Camera camera;
      camera.name = name;
      SFSAT_RETURN_IF_ERROR(ReadIntrinsics(intri_path, intri, name, &camera.intrinsics));
      SFSAT_RETURN_IF_ERROR(ReadExtrinsics(extri_path, extri, name, &camera.cam_from_world));
      rig.cameras.push_back(camera);
    }
    return rig;
  } catch (const cv::Exception& e) {
    return Status::Error("reading calibration " + intri_path + " / " + extri_path + ": " + e.msg);
  }
}

}  // namespace sfsat
