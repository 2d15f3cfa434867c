// Image files of the ground truth and the renderer's contact sheet.
//
//  - Depth PNG: CV_16UC1, depth along the optical axis (camera z) in millimetres,
//    0 = no surface. 65.535 m is the largest representable depth.
//  - Label PNG: CV_8UC1, one id per pixel (body part id, 0 = background).
//  - Contact sheet: tiles laid out row-major in a grid, each with a caption, as a
//    CV_8UC3 BGR image (for eyeballing renders, not for measurements).
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/util/status.h"

namespace sfsat {

// Depth in metres (CV_32FC1 or CV_64FC1; <= 0, NaN or inf = none) -> CV_16UC1 mm,
// rounded to the nearest millimetre and saturated at 65535.
cv::Mat DepthMetresToMillimetres(const cv::Mat& depth_m);
// CV_16UC1 mm -> CV_32FC1 metres (0 stays 0 = none).
cv::Mat DepthMillimetresToMetres(const cv::Mat& depth_mm);

// Reads a PNG as stored (any depth and channel count), as cv::imread with
// cv::IMREAD_UNCHANGED returns it: the common layouts through DecodePngFast
// (core/image/png_decoder.h), the others through OpenCV. Errors name the file
// (missing, truncated or corrupt) and start "<path>: cannot decode PNG" when the
// content is bad. A non-empty expected_size is compared with the size in the
// file's header before anything is decoded (so that a small file whose header
// claims a huge image is refused without allocating it).
StatusOr<cv::Mat> ReadPngUnchanged(const std::string& path, cv::Size expected_size = cv::Size());

// OK when image has the given depth (CV_8U or CV_16U) and channel count. Otherwise
// an error naming the path and what differs, the bit depth first: "<path>: 16-bit,
// expected 8-bit (<expected>)" or "<path>: expected <expected>, got 3 channel(s)";
// `expected` describes the format, e.g. "an 8-bit single-channel mask".
Status CheckPixelFormat(const std::string& path, const cv::Mat& image, int depth, int channels,
                        const std::string& expected);

// Writes any image cv::imwrite can store as PNG (8 or 16 bits, 1, 3 or 4
// channels; colour images in BGR order). Errors name the file, with OpenCV's
// message when it throws.
Status WritePng(const std::string& path, const cv::Mat& image);

// True when every pixel of a CV_8UC1 mask is 0 or 255 (branch-free per row).
bool IsBinaryMask(const cv::Mat& mask);

Status WriteDepthPng(const std::string& path, const cv::Mat& depth_mm);  // CV_16UC1
// Errors name the file: missing, undecodable (truncated), wrong type, or a size
// other than expected_size (when it is not empty).
StatusOr<cv::Mat> ReadDepthPng(const std::string& path, cv::Size expected_size = cv::Size());

Status WriteLabelPng(const std::string& path, const cv::Mat& labels);  // CV_8UC1
// Also fails when a label exceeds max_label.
StatusOr<cv::Mat> ReadLabelPng(const std::string& path, int max_label = 255,
                               cv::Size expected_size = cv::Size());

// A fixed palette for label images: 0 black, 1..9 distinct body-part colors, BGR.
cv::Mat ColorizeLabels(const cv::Mat& labels);
// The palette's color of one label (BGR).
cv::Vec3b LabelColor(int label);

// Tiles in a grid of `columns` columns; each cell is as large as the largest tile,
// tiles are centred in their cell on a dark grey background. Any tile type is
// accepted: CV_8UC3 as is, CV_8UC1 as grey, CV_8UC4 drops alpha, 16-bit and float
// single-channel images are stretched from 0 to their maximum. Captions (may be
// fewer than tiles, or empty) are drawn in a band above each tile.
cv::Mat MakeContactSheet(const std::vector<cv::Mat>& tiles, int columns,
                         const std::vector<std::string>& captions = {});

}  // namespace sfsat
