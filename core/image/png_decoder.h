// A fast decoder for the PNG layouts sfsat's sequences and models hold.
//
// Why not only cv::imread: reading a frame's 16 PNGs (8 color images, 8 masks
// at 640x480) took 36 ms of CPU per frame through OpenCV's libpng and zlib, the
// largest single step of `sfsat track` after the alignment. This decoder
// inflates each image's zlib stream in one call to libdeflate (a Debian
// package; faster than zlib's streaming inflate) and undoes the PNG row filters
// itself; docs/tracking.md has the measurements.
//
// What it decodes, exactly as cv::imread(path, cv::IMREAD_UNCHANGED) returns it:
//   colour type 0 (grey), 8 or 16 bits  -> CV_8UC1 / CV_16UC1
//   colour type 2 (RGB),  8 or 16 bits  -> CV_8UC3 / CV_16UC3, BGR order
//   colour type 6 (RGBA), 8 or 16 bits  -> CV_8UC4 / CV_16UC4, BGRA order
// 16-bit samples are converted from the file's big-endian order to native.
// Everything else (palettes, fewer than 8 bits, grey + alpha, transparency
// chunks, Adam7 interlacing, unknown critical chunks) is left to OpenCV: the
// result is then std::nullopt and the caller decodes the bytes with
// cv::imdecode, so the set of files that can be read does not change.
//
// Checked, each an error naming `name` and the field: the signature, IHDR's
// fields, every critical chunk's CRC, the zlib stream (its Adler-32 included)
// inflating to exactly the image's filtered size, each row's filter type, and
// an IEND chunk after the data, so that a truncated file is never returned as
// an image. Ancillary chunks are skipped unchecked, as libpng does by default.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/util/status.h"

namespace sfsat {

// The image size in the IHDR chunk of a PNG file's bytes (width, height), read
// without decoding anything; std::nullopt when the bytes do not start with a PNG
// signature and an IHDR chunk.
std::optional<cv::Size> PngHeaderSize(const std::vector<uint8_t>& bytes);

// Decodes a PNG file's bytes (see the top). `name` (a path) starts every error
// message: "<name>: cannot decode PNG: <what>".
StatusOr<std::optional<cv::Mat>> DecodePngFast(const std::vector<uint8_t>& bytes,
                                               const std::string& name);

}  // namespace sfsat
