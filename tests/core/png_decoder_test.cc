#include "core/image/png_decoder.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <libdeflate.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "core/image/image_io.h"

namespace sfsat {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

// ---- An independent PNG writer for the tests: any filter per row, any split of
// the zlib stream into IDAT chunks, extra chunks where asked. ----

void Put32(uint32_t v, std::vector<uint8_t>* out) {
  for (int shift = 24; shift >= 0; shift -= 8) out->push_back(static_cast<uint8_t>(v >> shift));
}

void PutChunk(const std::string& type, const std::vector<uint8_t>& data,
              std::vector<uint8_t>* out) {
  Put32(static_cast<uint32_t>(data.size()), out);
  std::vector<uint8_t> typed(type.begin(), type.end());
  typed.insert(typed.end(), data.begin(), data.end());
  out->insert(out->end(), typed.begin(), typed.end());
  Put32(libdeflate_crc32(0, typed.data(), typed.size()), out);
}

std::vector<uint8_t> Ihdr(uint32_t width, uint32_t height, int bit_depth, int color_type,
                          int interlace = 0) {
  std::vector<uint8_t> data;
  Put32(width, &data);
  Put32(height, &data);
  data.push_back(static_cast<uint8_t>(bit_depth));
  data.push_back(static_cast<uint8_t>(color_type));
  data.push_back(0);
  data.push_back(0);
  data.push_back(static_cast<uint8_t>(interlace));
  return data;
}

std::vector<uint8_t> Deflate(const std::vector<uint8_t>& raw) {
  libdeflate_compressor* c = libdeflate_alloc_compressor(6);
  std::vector<uint8_t> out(libdeflate_zlib_compress_bound(c, raw.size()));
  out.resize(libdeflate_zlib_compress(c, raw.data(), raw.size(), out.data(), out.size()));
  libdeflate_free_compressor(c);
  return out;
}

int Paeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  return pa <= pb && pa <= pc ? a : (pb <= pc ? b : c);
}

// The rows (file order: RGB, big-endian samples) filtered with filter(y), each
// preceded by its filter byte, as the PNG specification's 9.2 defines it.
std::vector<uint8_t> FilterRows(const std::vector<std::vector<uint8_t>>& rows, size_t bpp,
                                const std::function<int(int)>& filter) {
  std::vector<uint8_t> out;
  for (size_t y = 0; y < rows.size(); ++y) {
    const std::vector<uint8_t>& row = rows[y];
    const int f = filter(static_cast<int>(y));
    out.push_back(static_cast<uint8_t>(f));
    for (size_t i = 0; i < row.size(); ++i) {
      const int a = i >= bpp ? row[i - bpp] : 0;
      const int b = y > 0 ? rows[y - 1][i] : 0;
      const int c = y > 0 && i >= bpp ? rows[y - 1][i - bpp] : 0;
      const int predictor = f == 0   ? 0
                            : f == 1 ? a
                            : f == 2 ? b
                            : f == 3 ? (a + b) / 2
                                     : Paeth(a, b, c);
      out.push_back(static_cast<uint8_t>(row[i] - predictor));
    }
  }
  return out;
}

// A random image in file order: height rows of width * bpp bytes, smooth enough
// that every filter's predictor matters.
std::vector<std::vector<uint8_t>> RandomRows(int width, int height, size_t bpp, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> step(-6, 6);
  std::vector<std::vector<uint8_t>> rows(height, std::vector<uint8_t>(width * bpp));
  for (int y = 0; y < height; ++y) {
    for (size_t i = 0; i < rows[y].size(); ++i) {
      const int base = y > 0 ? rows[y - 1][i] : static_cast<int>(i * 7);
      rows[y][i] = static_cast<uint8_t>(base + step(rng));
    }
  }
  return rows;
}

struct PngParts {
  std::vector<uint8_t> ihdr;
  std::vector<uint8_t> zlib;
  int idat_chunks = 1;
  std::vector<std::pair<std::string, std::vector<uint8_t>>> before_data;  // extra chunks
  bool end = true;
};

std::vector<uint8_t> Assemble(const PngParts& parts) {
  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  PutChunk("IHDR", parts.ihdr, &png);
  for (const auto& [type, data] : parts.before_data) PutChunk(type, data, &png);
  const size_t n = parts.zlib.size();
  for (int k = 0; k < parts.idat_chunks; ++k) {
    const size_t begin = n * k / parts.idat_chunks, end = n * (k + 1) / parts.idat_chunks;
    PutChunk("IDAT", std::vector<uint8_t>(parts.zlib.begin() + begin, parts.zlib.begin() + end),
             &png);
  }
  if (parts.end) PutChunk("IEND", {}, &png);
  return png;
}

// The expected Mat of file-order rows: BGR(A) order, native 16-bit samples.
cv::Mat ExpectedMat(const std::vector<std::vector<uint8_t>>& rows, int width, int channels,
                    int bit_depth) {
  const int type = CV_MAKETYPE(bit_depth == 8 ? CV_8U : CV_16U, channels);
  cv::Mat m(static_cast<int>(rows.size()), width, type);
  const int bytes = bit_depth / 8;
  for (int y = 0; y < m.rows; ++y) {
    for (int x = 0; x < width; ++x) {
      for (int c = 0; c < channels; ++c) {
        const int source = channels >= 3 && (c == 0 || c == 2) ? 2 - c : c;
        const uint8_t* s = &rows[y][(static_cast<size_t>(x) * channels + source) * bytes];
        if (bytes == 1) {
          m.ptr<uint8_t>(y)[x * channels + c] = s[0];
        } else {
          m.ptr<uint16_t>(y)[x * channels + c] = static_cast<uint16_t>(s[0] << 8 | s[1]);
        }
      }
    }
  }
  return m;
}

bool SameMat(const cv::Mat& a, const cv::Mat& b) {
  return a.type() == b.type() && a.size() == b.size() &&
         cv::norm(a.reshape(1), b.reshape(1), cv::NORM_INF) == 0;
}

cv::Mat DecodeOrFail(const std::vector<uint8_t>& png) {
  StatusOr<std::optional<cv::Mat>> decoded = DecodePngFast(png, "t.png");
  EXPECT_TRUE(decoded.ok()) << decoded.message();
  if (!decoded.ok()) return cv::Mat();
  EXPECT_TRUE(decoded->has_value()) << "left to OpenCV";
  return decoded->has_value() ? **decoded : cv::Mat();
}

std::string ErrorOf(const std::vector<uint8_t>& png) {
  StatusOr<std::optional<cv::Mat>> decoded = DecodePngFast(png, "t.png");
  return decoded.ok() ? std::string("(decoded)") : decoded.message();
}

// ---- Oracles ----

// OpenCV's own writer and reader: every supported type, odd sizes, three
// compression levels; the result equals cv::imdecode's bit for bit.
TEST(PngDecoderTest, EqualsOpenCvOnItsOwnFiles) {
  std::mt19937 rng(7);
  for (int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3, CV_16UC4}) {
    for (const cv::Size size : {cv::Size(1, 1), cv::Size(7, 3), cv::Size(64, 48)}) {
      cv::Mat image(size, type);
      cv::randu(image, 0, CV_MAT_DEPTH(type) == CV_8U ? 256 : 65536);
      // A smooth band too, so that OpenCV's writer picks several filters.
      for (int y = 0; y < image.rows / 2; ++y) image.row(y).setTo(cv::Scalar::all(y * 3));
      for (int level : {0, 1, 9}) {
        std::vector<uint8_t> png;
        ASSERT_TRUE(cv::imencode(".png", image, png, {cv::IMWRITE_PNG_COMPRESSION, level}));
        const cv::Mat expected = cv::imdecode(png, cv::IMREAD_UNCHANGED);
        const cv::Mat decoded = DecodeOrFail(png);
        EXPECT_TRUE(SameMat(decoded, expected))
            << "type " << type << " size " << size << " level " << level;
        EXPECT_TRUE(SameMat(decoded, image)) << "type " << type << " size " << size;
      }
    }
  }
}

// Every filter type, in every row position, for 1-8 bytes per pixel, with the
// stream split over several IDAT chunks and an ancillary chunk before them.
TEST(PngDecoderTest, UndoesEveryFilter) {
  struct Layout {
    int color_type, bit_depth, channels;
  };
  const Layout layouts[] = {{0, 8, 1}, {2, 8, 3}, {6, 8, 4}, {0, 16, 1}, {2, 16, 3}, {6, 16, 4}};
  for (const Layout& layout : layouts) {
    const size_t bpp = static_cast<size_t>(layout.channels) * layout.bit_depth / 8;
    const int width = 13, height = 11;
    const auto rows =
        RandomRows(width, height, bpp, 100 + layout.color_type * 17 + layout.bit_depth);
    for (int first_filter = 0; first_filter < 5; ++first_filter) {
      PngParts parts;
      parts.ihdr = Ihdr(width, height, layout.bit_depth, layout.color_type);
      parts.zlib = Deflate(FilterRows(rows, bpp, [&](int y) { return (first_filter + y) % 5; }));
      parts.idat_chunks = 3;
      parts.before_data = {{"tEXt", {'k', 0, 'v'}}};
      const std::vector<uint8_t> png = Assemble(parts);
      const cv::Mat expected = ExpectedMat(rows, width, layout.channels, layout.bit_depth);
      EXPECT_TRUE(SameMat(DecodeOrFail(png), expected))
          << "colour type " << layout.color_type << " bits " << layout.bit_depth << " filters from "
          << first_filter;
      EXPECT_TRUE(SameMat(cv::imdecode(png, cv::IMREAD_UNCHANGED), expected))
          << "the test's writer disagrees with OpenCV";
    }
  }
}

// Layouts it leaves to OpenCV come back as nullopt, and ReadPngUnchanged then
// returns what cv::imread does.
TEST(PngDecoderTest, LeavesOtherLayoutsToOpenCv) {
  const auto rows8 = RandomRows(6, 4, 1, 3);
  const std::vector<uint8_t> filtered = FilterRows(rows8, 1, [](int) { return 0; });
  std::vector<PngParts> cases(5);
  cases[0].ihdr = Ihdr(6, 4, 8, 3);  // palette
  cases[0].before_data = {{"PLTE", std::vector<uint8_t>(256 * 3, 77)}};
  cases[1].ihdr = Ihdr(6, 4, 8, 0);  // grey with a transparent value
  cases[1].before_data = {{"tRNS", {0, 5}}};
  cases[2].ihdr = Ihdr(12, 4, 4, 0);  // 4-bit grey: 6 bytes a row as well
  cases[3].ihdr = Ihdr(3, 4, 8, 4);   // grey + alpha: 6 bytes a row
  cases[4].ihdr = Ihdr(6, 4, 8, 0, /*interlace=*/1);
  const std::string dir = std::string(SFSAT_TEST_TMP_DIR) + "/png_decoder_test";
  std::filesystem::create_directories(dir);
  for (size_t k = 0; k < cases.size(); ++k) {
    cases[k].zlib = Deflate(filtered);
    const std::vector<uint8_t> png = Assemble(cases[k]);
    StatusOr<std::optional<cv::Mat>> decoded = DecodePngFast(png, "t.png");
    ASSERT_TRUE(decoded.ok()) << "case " << k << ": " << decoded.message();
    EXPECT_FALSE(decoded->has_value()) << "case " << k;
    const std::string path = dir + "/case" + std::to_string(k) + ".png";
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
    const cv::Mat expected = cv::imread(path, cv::IMREAD_UNCHANGED);
    StatusOr<cv::Mat> read = ReadPngUnchanged(path);
    if (expected.empty()) {
      EXPECT_FALSE(read.ok()) << "case " << k;
    } else {
      ASSERT_TRUE(read.ok()) << "case " << k << ": " << read.message();
      EXPECT_TRUE(SameMat(*read, expected)) << "case " << k;
    }
  }
}

// ---- Hostile inputs: an error naming the file and the field, never an image ----

TEST(PngDecoderTest, RejectsCorruptFilesNamingTheField) {
  const auto rows = RandomRows(9, 5, 3, 11);
  const std::vector<uint8_t> filtered = FilterRows(rows, 3, [](int y) { return y % 5; });
  PngParts good;
  good.ihdr = Ihdr(9, 5, 8, 2);
  good.zlib = Deflate(filtered);
  ASSERT_FALSE(DecodeOrFail(Assemble(good)).empty());

  EXPECT_EQ(ErrorOf({'G', 'I', 'F', '8'}), "t.png: cannot decode PNG: not a PNG file (signature)");
  {
    PngParts p = good;
    p.ihdr = Ihdr(0, 5, 8, 2);
    EXPECT_THAT(ErrorOf(Assemble(p)), HasSubstr("IHDR: image size 0x5"));
    p.ihdr = Ihdr(9, 5, 8, 5);
    EXPECT_THAT(ErrorOf(Assemble(p)), HasSubstr("IHDR: colour type 5"));
    p.ihdr = Ihdr(9, 5, 4, 2);
    EXPECT_THAT(ErrorOf(Assemble(p)), HasSubstr("IHDR: bit depth 4 with colour type 2"));
    p.ihdr = Ihdr(9, 5, 8, 2, 2);
    EXPECT_THAT(ErrorOf(Assemble(p)), HasSubstr("IHDR: interlace method 2"));
  }
  {
    // A huge size with little data: refused before allocating it.
    PngParts p = good;
    p.ihdr = Ihdr(2000000000, 2000000000, 16, 6);
    EXPECT_THAT(ErrorOf(Assemble(p)), HasSubstr("image size 2000000000x2000000000 is too large"));
    p.ihdr = Ihdr(60000, 60000, 8, 2);
    EXPECT_THAT(ErrorOf(Assemble(p)), HasSubstr("IDAT: the image data ends early (truncated)"));
  }
  {
    PngParts p = good;
    p.end = false;
    EXPECT_THAT(ErrorOf(Assemble(p)), HasSubstr("no IEND chunk (truncated file)"));
  }
  {
    // A well-formed stream of fewer rows, and one of more, than IHDR says.
    PngParts p = good;
    p.zlib = Deflate(std::vector<uint8_t>(filtered.begin(), filtered.end() - 28));
    EXPECT_THAT(ErrorOf(Assemble(p)), HasSubstr("IDAT: the image data ends early (truncated)"));
    std::vector<uint8_t> longer = filtered;
    longer.insert(longer.end(), 28, 0);
    p.zlib = Deflate(longer);
    EXPECT_THAT(ErrorOf(Assemble(p)), HasSubstr("IDAT: more image data than IHDR's size holds"));
  }
  {
    PngParts p = good;
    std::vector<uint8_t> bad_filter = filtered;
    bad_filter[2 * (9 * 3 + 1)] = 7;  // row 2's filter byte
    p.zlib = Deflate(bad_filter);
    EXPECT_THAT(ErrorOf(Assemble(p)), HasSubstr("t.png: cannot decode PNG: row 2: filter type 7"));
  }
  {
    // A flipped bit inside the stream with the chunk's CRC recomputed: the
    // stream's own checks (Adler-32 or its structure) catch it.
    PngParts p = good;
    p.zlib[p.zlib.size() / 2] ^= 0x10;
    EXPECT_THAT(ErrorOf(Assemble(p)), HasSubstr("IDAT: "));
  }
  {
    // The same flip without recomputing the CRC.
    std::vector<uint8_t> png = Assemble(good);
    png[33 + 8 + 3] ^= 0x10;  // inside the first IDAT's data
    EXPECT_THAT(ErrorOf(png), HasSubstr("IDAT chunk: CRC mismatch (corrupt file)"));
  }
  {
    std::vector<uint8_t> png = Assemble(good);
    std::vector<uint8_t> no_header = png;
    no_header.erase(no_header.begin() + 8, no_header.begin() + 33);  // drop IHDR
    EXPECT_THAT(ErrorOf(no_header), HasSubstr("the first chunk is not IHDR"));
  }
  // Every truncation is an error: no prefix of the file decodes.
  const std::vector<uint8_t> png = Assemble(good);
  for (size_t n = 0; n < png.size(); ++n) {
    const std::string message = ErrorOf(std::vector<uint8_t>(png.begin(), png.begin() + n));
    EXPECT_THAT(message, StartsWith("t.png: cannot decode PNG: ")) << "first " << n << " bytes";
  }
}

// Random damage (flipped bytes, overwritten lengths, cut or repeated spans) of a
// valid file, with and without the CRCs recomputed: never a crash (the
// sanitizer build checks the reads), and any image returned has IHDR's size and
// type. Fixed seed.
TEST(PngDecoderTest, SurvivesRandomDamage) {
  const auto rows = RandomRows(17, 9, 3, 29);
  PngParts good;
  good.ihdr = Ihdr(17, 9, 8, 2);
  good.zlib = Deflate(FilterRows(rows, 3, [](int y) { return y % 5; }));
  good.idat_chunks = 2;
  const std::vector<uint8_t> png = Assemble(good);
  const cv::Mat expected = ExpectedMat(rows, 17, 3, 8);
  std::mt19937 rng(41);
  int errors = 0, images = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<uint8_t> damaged = png;
    std::uniform_int_distribution<size_t> at(0, damaged.size() - 1);
    switch (trial % 4) {
      case 0:
        for (int k = 0; k < 1 + trial % 3; ++k)
          damaged[at(rng)] ^= static_cast<uint8_t>(1 + rng() % 255);
        break;
      case 1: {  // a chunk length field overwritten
        const size_t i = at(rng);
        for (size_t k = i; k < std::min(damaged.size(), i + 4); ++k) damaged[k] = rng() & 0xff;
        break;
      }
      case 2:
        damaged.erase(damaged.begin() + static_cast<long>(at(rng)), damaged.end());
        break;
      default: {  // a span repeated
        const size_t i = at(rng), n = std::min<size_t>(1 + rng() % 40, damaged.size() - i);
        const std::vector<uint8_t> span(damaged.begin() + static_cast<long>(i),
                                        damaged.begin() + static_cast<long>(i + n));
        damaged.insert(damaged.begin() + static_cast<long>(i), span.begin(), span.end());
      }
    }
    const StatusOr<std::optional<cv::Mat>> decoded = DecodePngFast(damaged, "t.png");
    if (!decoded.ok()) {
      EXPECT_THAT(decoded.message(), StartsWith("t.png: cannot decode PNG: "));
      ++errors;
    } else {
      // Only damage that spared every critical byte (e.g. after IEND) decodes,
      // and then to the original image.
      ASSERT_TRUE(decoded->has_value()) << "trial " << trial;
      EXPECT_TRUE(SameMat(**decoded, expected)) << "trial " << trial;
      ++images;
    }
  }
  // Most damage lands on checked bytes (CRCs, Adler-32, sizes).
  EXPECT_GT(errors, 2500);
  EXPECT_EQ(errors + images, 3000);
}

// Through the file reader: a truncated or missing file names the path.
TEST(PngDecoderTest, ReaderErrorsNameThePath) {
  const std::string dir = std::string(SFSAT_TEST_TMP_DIR) + "/png_decoder_test";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/cut.png";
  cv::Mat image(32, 32, CV_8UC3, cv::Scalar(10, 20, 30));
  ASSERT_TRUE(cv::imwrite(path, image));
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 5);
  StatusOr<cv::Mat> read = ReadPngUnchanged(path);
  ASSERT_FALSE(read.ok());
  EXPECT_THAT(read.message(), StartsWith(path + ": cannot decode PNG: ")) << read.message();
  EXPECT_THAT(ReadPngUnchanged(dir + "/none.png").message(), HasSubstr("none.png: missing file"));
}

}  // namespace
}  // namespace sfsat
