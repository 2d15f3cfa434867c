#include "core/image/image_io.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/image/png_decoder.h"

namespace sfsat {

cv::Mat DepthMetresToMillimetres(const cv::Mat& depth_m) {
  CV_Assert(depth_m.channels() == 1 && (depth_m.depth() == CV_32F || depth_m.depth() == CV_64F));
  cv::Mat metres;
  depth_m.convertTo(metres, CV_64F);
  cv::Mat out(depth_m.size(), CV_16UC1);
  for (int r = 0; r < metres.rows; ++r) {
    const double* in = metres.ptr<double>(r);
    uint16_t* o = out.ptr<uint16_t>(r);
    for (int c = 0; c < metres.cols; ++c) {
      const double mm = in[c] * 1000.0;
      if (!std::isfinite(in[c]) || !(mm > 0.0)) {
        o[c] = 0;
      } else {
        o[c] = static_cast<uint16_t>(std::clamp(std::round(mm), 1.0, 65535.0));
      }
    }
  }
  return out;
}

cv::Mat DepthMillimetresToMetres(const cv::Mat& depth_mm) {
  CV_Assert(depth_mm.type() == CV_16UC1);
  cv::Mat out;
  depth_mm.convertTo(out, CV_32F, 1e-3);
  return out;
}

Status WritePng(const std::string& path, const cv::Mat& image) {
  try {
    if (!cv::imwrite(path, image)) return Status::Error(path + ": cannot write PNG");
  } catch (const cv::Exception& e) {
    return Status::Error(path + ": cannot write PNG: " + e.msg);
  }
  return Status::Ok();
}

Status CheckPixelFormat(const std::string& path, const cv::Mat& image, int depth, int channels,
                        const std::string& expected) {
  const auto bits = [](int d) -> std::string {
    if (d == CV_8U) return "8-bit";
    if (d == CV_16U) return "16-bit";
    return "neither 8- nor 16-bit";
  };
  if (image.depth() != depth) {
    return Status::Error(path + ": " + bits(image.depth()) + ", expected " + bits(depth) + " (" +
                         expected + ")");
  }
  if (image.channels() != channels) {
    return Status::Error(path + ": expected " + expected + ", got " +
                         std::to_string(image.channels()) + " channel(s)");
  }
  return Status::Ok();
}

namespace {

Status CheckSize(const std::string& path, const cv::Mat& image, cv::Size expected) {
  if (expected.area() > 0 && image.size() != expected) {
    return Status::Error(path + ": image is " + std::to_string(image.cols) + "x" +
                         std::to_string(image.rows) + ", expected " +
                         std::to_string(expected.width) + "x" + std::to_string(expected.height));
  }
  return Status::Ok();
}

}  // namespace

StatusOr<cv::Mat> ReadPngUnchanged(const std::string& path, cv::Size expected_size) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return Status::Error(path + ": missing file");
  std::ifstream file(path, std::ios::binary);
  std::vector<uint8_t> bytes(std::filesystem::file_size(path, ec));
  if (ec || !file.read(reinterpret_cast<char*>(bytes.data()),
                       static_cast<std::streamsize>(bytes.size()))) {
    return Status::Error(path + ": cannot read the file");
  }
  if (!expected_size.empty()) {
    const std::optional<cv::Size> header = PngHeaderSize(bytes);
    if (!header) return Status::Error(path + ": cannot decode PNG: no PNG signature and IHDR");
    if (*header != expected_size) {
      return Status::Error(path + ": image is " + std::to_string(header->width) + "x" +
                           std::to_string(header->height) + ", expected " +
                           std::to_string(expected_size.width) + "x" +
                           std::to_string(expected_size.height) +
                           " (the size in its PNG header; not decoded)");
    }
  }
  SFSAT_ASSIGN_OR_RETURN(std::optional<cv::Mat> fast, DecodePngFast(bytes, path));
  if (fast) return std::move(*fast);
  // A layout the fast decoder leaves to OpenCV (png_decoder.h).
  cv::Mat image;
  try {
    image = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    return Status::Error(path + ": cannot decode PNG: " + e.msg);
  }
  if (image.empty()) return Status::Error(path + ": cannot decode PNG (truncated or corrupt file)");
  return image;
}

bool IsBinaryMask(const cv::Mat& mask) {
  CV_Assert(mask.type() == CV_8UC1);
  for (int r = 0; r < mask.rows; ++r) {
    const uint8_t* row = mask.ptr<uint8_t>(r);
    // No early exit inside the row, so that the loop vectorises.
    uint8_t bad = 0;
    for (int c = 0; c < mask.cols; ++c) bad |= static_cast<uint8_t>(row[c] != 0 && row[c] != 255);
    if (bad) return false;
  }
  return true;
}

Status WriteDepthPng(const std::string& path, const cv::Mat& depth_mm) {
  if (depth_mm.type() != CV_16UC1)
    return Status::Error(path + ": depth must be CV_16UC1 millimetres");
  return WritePng(path, depth_mm);
}

StatusOr<cv::Mat> ReadDepthPng(const std::string& path, cv::Size expected_size) {
  SFSAT_ASSIGN_OR_RETURN(cv::Mat image, ReadPngUnchanged(path, expected_size));
  SFSAT_RETURN_IF_ERROR(
      CheckPixelFormat(path, image, CV_16U, 1, "a 16-bit single-channel depth PNG (millimetres)"));
  SFSAT_RETURN_IF_ERROR(CheckSize(path, image, expected_size));
  return image;
}

Status WriteLabelPng(const std::string& path, const cv::Mat& labels) {
  if (labels.type() != CV_8UC1) return Status::Error(path + ": labels must be CV_8UC1");
  return WritePng(path, labels);
}

StatusOr<cv::Mat> ReadLabelPng(const std::string& path, int max_label, cv::Size expected_size) {
  SFSAT_ASSIGN_OR_RETURN(cv::Mat image, ReadPngUnchanged(path, expected_size));
  SFSAT_RETURN_IF_ERROR(
      CheckPixelFormat(path, image, CV_8U, 1, "an 8-bit single-channel label PNG"));
  SFSAT_RETURN_IF_ERROR(CheckSize(path, image, expected_size));
  double max_value = 0;
  cv::minMaxLoc(image, nullptr, &max_value);
  if (max_value > max_label) {
    return Status::Error(path + ": label " + std::to_string(static_cast<int>(max_value)) +
                         " exceeds the largest valid label " + std::to_string(max_label));
  }
  return image;
}

cv::Vec3b LabelColor(int label) {
  // 0 background, 1-9 the body parts, 10 the first trunk segment (body_model.h;
  // darker than the torso's gray); further segments get hash colors.
  static const cv::Vec3b kPalette[11] = {{0, 0, 0},       {180, 180, 180}, {40, 40, 230},
                                         {120, 120, 255}, {230, 60, 40},   {255, 170, 120},
                                         {40, 200, 40},   {150, 255, 150}, {0, 200, 230},
                                         {150, 240, 255}, {110, 110, 110}};
  if (label >= 0 && label < 11) return kPalette[label];
  // Ids beyond the palette get a deterministic hash color.
  return cv::Vec3b(static_cast<uint8_t>(label * 53), static_cast<uint8_t>(label * 97),
                   static_cast<uint8_t>(label * 151));
}

cv::Mat ColorizeLabels(const cv::Mat& labels) {
  CV_Assert(labels.type() == CV_8UC1);
  cv::Mat out(labels.size(), CV_8UC3);
  for (int r = 0; r < labels.rows; ++r) {
    const uint8_t* in = labels.ptr<uint8_t>(r);
    cv::Vec3b* o = out.ptr<cv::Vec3b>(r);
    for (int c = 0; c < labels.cols; ++c) o[c] = LabelColor(in[c]);
  }
  return out;
}

namespace {

cv::Mat ToBgr8(const cv::Mat& tile) {
  if (tile.empty()) return tile;
  cv::Mat single = tile;
  if (tile.channels() == 3 && tile.depth() == CV_8U) return tile;
  if (tile.channels() == 4) {
    cv::Mat bgr;
    cv::cvtColor(tile, bgr, cv::COLOR_BGRA2BGR);
    return ToBgr8(bgr);
  }
  if (tile.channels() == 3) {  // 3-channel non-8-bit: stretch each channel jointly
    double max_value = 0;
    cv::minMaxLoc(tile.reshape(1), nullptr, &max_value);
    cv::Mat out;
    tile.convertTo(out, CV_8UC3, max_value > 0 ? 255.0 / max_value : 1.0);
    return out;
  }
  if (tile.channels() != 1) {
    std::vector<cv::Mat> planes;
    cv::split(tile, planes);
    return ToBgr8(planes[0]);
  }
  cv::Mat gray;
  if (tile.depth() == CV_8U) {
    gray = tile;
  } else {
    cv::Mat as_float;
    tile.convertTo(as_float, CV_32F);
    cv::patchNaNs(as_float, 0.0);
    double max_value = 0;
    cv::minMaxLoc(as_float, nullptr, &max_value);
    as_float.convertTo(gray, CV_8U, max_value > 0 ? 255.0 / max_value : 1.0);
  }
  cv::Mat bgr;
  cv::cvtColor(gray, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

}  // namespace

cv::Mat MakeContactSheet(const std::vector<cv::Mat>& tiles, int columns,
                         const std::vector<std::string>& captions) {
  const int n = static_cast<int>(tiles.size());
  if (n == 0) return cv::Mat();
  columns = std::clamp(columns, 1, n);
  const int rows = (n + columns - 1) / columns;
  int cell_w = 1, cell_h = 1;
  for (const cv::Mat& t : tiles) {
    cell_w = std::max(cell_w, t.cols);
    cell_h = std::max(cell_h, t.rows);
  }
  const double font_scale = std::clamp(cell_w / 400.0, 0.35, 1.0);
  int baseline = 0;
  const cv::Size text = cv::getTextSize("Ag", cv::FONT_HERSHEY_SIMPLEX, font_scale, 1, &baseline);
  const int band = captions.empty() ? 0 : text.height + baseline + 6;
  const int gap = 4;
  const int sheet_w = columns * cell_w + (columns + 1) * gap;
  const int sheet_h = rows * (cell_h + band) + (rows + 1) * gap;
  cv::Mat sheet(sheet_h, sheet_w, CV_8UC3, cv::Scalar(40, 40, 40));
  for (int i = 0; i < n; ++i) {
    const int x0 = gap + (i % columns) * (cell_w + gap);
    const int y0 = gap + (i / columns) * (cell_h + band + gap);
    if (band > 0 && i < static_cast<int>(captions.size()) && !captions[i].empty()) {
      cv::putText(sheet, captions[i], cv::Point(x0 + 2, y0 + text.height + 2),
                  cv::FONT_HERSHEY_SIMPLEX, font_scale, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    }
    const cv::Mat bgr = ToBgr8(tiles[i]);
    if (bgr.empty()) continue;
    const int ox = x0 + (cell_w - bgr.cols) / 2;
    const int oy = y0 + band + (cell_h - bgr.rows) / 2;
    bgr.copyTo(sheet(cv::Rect(ox, oy, bgr.cols, bgr.rows)));
  }
  return sheet;
}

}  // namespace sfsat
