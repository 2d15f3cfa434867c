#include "core/image/png_decoder.h"

#include <libdeflate.h>

#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>

namespace sfsat {
namespace {

constexpr uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

uint32_t BigEndian32(const uint8_t* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | uint32_t{p[3]};
}

// IHDR's fields (PNG specification, 11.2.2).
struct Header {
  uint32_t width = 0;
  uint32_t height = 0;
  int bit_depth = 0;
  int color_type = 0;
  int interlace = 0;
};

// Samples per pixel of a colour type, 0 for an invalid one.
int ChannelsOf(int color_type) {
  switch (color_type) {
    case 0:
      return 1;  // grey
    case 2:
      return 3;  // RGB
    case 3:
      return 1;  // palette index
    case 4:
      return 2;  // grey + alpha
    case 6:
      return 4;  // RGBA
    default:
      return 0;
  }
}

bool ValidBitDepth(int color_type, int bit_depth) {
  switch (color_type) {
    case 0:
      return bit_depth == 1 || bit_depth == 2 || bit_depth == 4 || bit_depth == 8 ||
             bit_depth == 16;
    case 3:
      return bit_depth == 1 || bit_depth == 2 || bit_depth == 4 || bit_depth == 8;
    default:
      return bit_depth == 8 || bit_depth == 16;
  }
}

int PaethPredictor(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a);
  const int pb = std::abs(p - b);
  const int pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}

// Undoes one row's filter in place (PNG specification, 9.2), for kBpp bytes per
// pixel. previous is the row above, already unfiltered (null for the first row:
// all zero). The bytes to the left are carried in registers (left[], up_left[]):
// read back from memory instead, each byte would wait for the store of the one
// kBpp before it (about 4x slower for the Sub filter of RGB rows).
template <int kBpp>
bool UnfilterRow(int filter, const uint8_t* previous, uint8_t* row, size_t size) {
  uint8_t left[kBpp] = {};
  switch (filter) {
    case 0:  // None
      return true;
    case 1:  // Sub
      for (size_t i = 0; i < size; i += kBpp) {
        for (int c = 0; c < kBpp; ++c) {
          left[c] = static_cast<uint8_t>(row[i + c] + left[c]);
          row[i + c] = left[c];
        }
      }
      return true;
    case 2:  // Up
      if (previous == nullptr) return true;
      for (size_t i = 0; i < size; ++i) row[i] = static_cast<uint8_t>(row[i] + previous[i]);
      return true;
    case 3:  // Average
      for (size_t i = 0; i < size; i += kBpp) {
        for (int c = 0; c < kBpp; ++c) {
          const int up = previous != nullptr ? previous[i + c] : 0;
          left[c] = static_cast<uint8_t>(row[i + c] + ((left[c] + up) >> 1));
          row[i + c] = left[c];
        }
      }
      return true;
    case 4: {  // Paeth (with no row above it predicts the left byte: Sub)
      if (previous == nullptr) return UnfilterRow<kBpp>(1, nullptr, row, size);
      uint8_t up_left[kBpp] = {};
      for (size_t i = 0; i < size; i += kBpp) {
        for (int c = 0; c < kBpp; ++c) {
          const uint8_t up = previous[i + c];
          left[c] = static_cast<uint8_t>(row[i + c] + PaethPredictor(left[c], up, up_left[c]));
          up_left[c] = up;
          row[i + c] = left[c];
        }
      }
      return true;
    }
    default:
      return false;
  }
}

// UnfilterRow for the bytes per pixel of the supported layouts.
bool UnfilterRowOfPixelSize(size_t bpp, int filter, const uint8_t* previous, uint8_t* row,
                            size_t size) {
  switch (bpp) {
    case 1:
      return UnfilterRow<1>(filter, previous, row, size);
    case 2:
      return UnfilterRow<2>(filter, previous, row, size);
    case 3:
      return UnfilterRow<3>(filter, previous, row, size);
    case 4:
      return UnfilterRow<4>(filter, previous, row, size);
    case 6:
      return UnfilterRow<6>(filter, previous, row, size);
    default:
      return UnfilterRow<8>(filter, previous, row, size);
  }
}

// One unfiltered row into an image row: RGB(A) to BGR(A), 16-bit samples to
// native order.
void StoreRow(const uint8_t* in, int width, int channels, int bit_depth, uint8_t* out) {
  const size_t samples = static_cast<size_t>(width) * channels;
  if (bit_depth == 8) {
    if (channels == 1) {
      std::memcpy(out, in, samples);
      return;
    }
    for (size_t i = 0; i < samples; i += channels) {
      out[i] = in[i + 2];
      out[i + 1] = in[i + 1];
      out[i + 2] = in[i];
      if (channels == 4) out[i + 3] = in[i + 3];
    }
    return;
  }
  // 16 bits: big-endian in the file, native in the Mat.
  uint16_t* target = reinterpret_cast<uint16_t*>(out);
  for (size_t i = 0; i < samples; i += channels) {
    for (int c = 0; c < channels; ++c) {
      const int source = channels >= 3 && c != 1 && c != 3 ? 2 - c : c;
      const uint8_t* sample = in + 2 * (i + source);
      target[i + c] = static_cast<uint16_t>((sample[0] << 8) | sample[1]);
    }
  }
}

struct DecompressorDeleter {
  void operator()(libdeflate_decompressor* d) const { libdeflate_free_decompressor(d); }
};

}  // namespace

std::optional<cv::Size> PngHeaderSize(const std::vector<uint8_t>& bytes) {
  // Signature (8 bytes), IHDR's length and type (8), width (4), height (4).
  if (bytes.size() < 24 || std::memcmp(bytes.data(), kSignature, sizeof(kSignature)) != 0 ||
      std::memcmp(&bytes[12], "IHDR", 4) != 0) {
    return std::nullopt;
  }
  const uint32_t width = BigEndian32(&bytes[16]), height = BigEndian32(&bytes[20]);
  if (width > 0x7fffffffu || height > 0x7fffffffu) return std::nullopt;
  return cv::Size(static_cast<int>(width), static_cast<int>(height));
}

StatusOr<std::optional<cv::Mat>> DecodePngFast(const std::vector<uint8_t>& bytes,
                                               const std::string& name) {
  const auto error = [&name](const std::string& what) {
    return Status::Error(name + ": cannot decode PNG: " + what);
  };
  if (bytes.size() < sizeof(kSignature) ||
      std::memcmp(bytes.data(), kSignature, sizeof(kSignature)) != 0) {
    return error("not a PNG file (signature)");
  }
  Header header;
  bool have_header = false;
  bool have_end = false;
  std::vector<uint8_t> compressed;  // the IDAT chunks' data, concatenated
  size_t offset = sizeof(kSignature);
  while (offset < bytes.size()) {
    if (bytes.size() - offset < 12)
      return error("truncated chunk at byte " + std::to_string(offset));
    const uint32_t length = BigEndian32(&bytes[offset]);
    const uint8_t* type = &bytes[offset + 4];
    const std::string type_name(reinterpret_cast<const char*>(type), 4);
    if (length > 0x7fffffffu || length > bytes.size() - offset - 12) {
      return error(type_name + " chunk: length " + std::to_string(length) +
                   " runs past the end of the file (truncated)");
    }
    const uint8_t* data = type + 4;
    const bool critical = (type[0] & 0x20) == 0;
    if (critical) {
      const uint32_t stored_crc = BigEndian32(data + length);
      const uint32_t crc = libdeflate_crc32(0, type, length + 4);
      if (crc != stored_crc) return error(type_name + " chunk: CRC mismatch (corrupt file)");
    }
    offset += 12 + size_t{length};
    if (!have_header && type_name != "IHDR") return error("the first chunk is not IHDR");
    if (type_name == "IHDR") {
      if (have_header) return error("IHDR: a second IHDR chunk");
      if (length != 13) return error("IHDR: length " + std::to_string(length) + ", expected 13");
      header.width = BigEndian32(data);
      header.height = BigEndian32(data + 4);
      header.bit_depth = data[8];
      header.color_type = data[9];
      header.interlace = data[12];
      if (header.width == 0 || header.height == 0 || header.width > 0x7fffffffu ||
          header.height > 0x7fffffffu) {
        return error("IHDR: image size " + std::to_string(header.width) + "x" +
                     std::to_string(header.height));
      }
      if (ChannelsOf(header.color_type) == 0) {
        return error("IHDR: colour type " + std::to_string(header.color_type));
      }
      if (!ValidBitDepth(header.color_type, header.bit_depth)) {
        return error("IHDR: bit depth " + std::to_string(header.bit_depth) + " with colour type " +
                     std::to_string(header.color_type));
      }
      if (data[10] != 0) return error("IHDR: compression method " + std::to_string(data[10]));
      if (data[11] != 0) return error("IHDR: filter method " + std::to_string(data[11]));
      if (header.interlace > 1) return error("IHDR: interlace method " + std::to_string(data[12]));
      have_header = true;
    } else if (type_name == "IDAT") {
      compressed.insert(compressed.end(), data, data + length);
    } else if (type_name == "IEND") {
      have_end = true;
      break;
    } else if (type_name == "tRNS") {
      return std::optional<cv::Mat>();  // transparency: OpenCV's rules for it
    } else if (critical && type_name != "PLTE") {
      return std::optional<cv::Mat>();  // an unknown critical chunk: OpenCV decides
    }
  }
  if (!have_header) return error("no IHDR chunk");
  if (!have_end) return error("no IEND chunk (truncated file)");
  const int channels = ChannelsOf(header.color_type);
  const bool supported =
      (header.color_type == 0 || header.color_type == 2 || header.color_type == 6) &&
      header.bit_depth >= 8 && header.interlace == 0;
  if (!supported) return std::optional<cv::Mat>();
  if (compressed.empty()) return error("no IDAT chunk");

  const size_t bpp = static_cast<size_t>(channels) * header.bit_depth / 8;
  const size_t row_bytes = bpp * header.width;
  const size_t filtered_size = (row_bytes + 1) * header.height;
  // cv::Mat sizes are ints; a larger image is not one sfsat reads.
  if (row_bytes > 0x7fffffffu / 2 || filtered_size > (size_t{1} << 34)) {
    return error("IHDR: image size " + std::to_string(header.width) + "x" +
                 std::to_string(header.height) + " is too large");
  }
  // DEFLATE expands at most 1032-fold (a 258-byte match per two bits), so a
  // stream too short for IHDR's size is caught before allocating that size.
  if (filtered_size / 1100 > compressed.size()) {
    return error("IDAT: the image data ends early (truncated)");
  }
  // Not zero-filled: the inflation writes every byte or fails.
  const std::unique_ptr<uint8_t[]> filtered(new (std::nothrow) uint8_t[filtered_size]);
  if (!filtered) return error("out of memory for " + std::to_string(filtered_size) + " bytes");
  const std::unique_ptr<libdeflate_decompressor, DecompressorDeleter> decompressor(
      libdeflate_alloc_decompressor());
  if (!decompressor) return error("out of memory for the decompressor");
  const libdeflate_result result =
      libdeflate_zlib_decompress(decompressor.get(), compressed.data(), compressed.size(),
                                 filtered.get(), filtered_size, nullptr);
  switch (result) {
    case LIBDEFLATE_SUCCESS:
      break;
    case LIBDEFLATE_SHORT_OUTPUT:
      return error("IDAT: the image data ends early (truncated)");
    case LIBDEFLATE_INSUFFICIENT_SPACE:
      return error("IDAT: more image data than IHDR's size holds");
    default:
      return error("IDAT: corrupt zlib stream");
  }

  const int type = CV_MAKETYPE(header.bit_depth == 8 ? CV_8U : CV_16U, channels);
  cv::Mat image(static_cast<int>(header.height), static_cast<int>(header.width), type);
  const uint8_t* previous = nullptr;
  for (uint32_t y = 0; y < header.height; ++y) {
    uint8_t* line = filtered.get() + static_cast<size_t>(y) * (row_bytes + 1);
    const int filter = line[0];
    uint8_t* row = line + 1;
    if (!UnfilterRowOfPixelSize(bpp, filter, previous, row, row_bytes)) {
      return error("row " + std::to_string(y) + ": filter type " + std::to_string(filter));
    }
    StoreRow(row, static_cast<int>(header.width), channels, header.bit_depth,
             image.ptr<uint8_t>(static_cast<int>(y)));
    previous = row;
  }
  return std::optional<cv::Mat>(std::move(image));
}

}  // namespace sfsat
