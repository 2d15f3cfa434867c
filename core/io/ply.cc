#include "core/io/ply.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

namespace sfsat {

Status PlyMesh::Check() const {
  const size_t n = positions.size();
  if (!normals.empty() && normals.size() != n) {
    return Status::Error("ply: " + std::to_string(normals.size()) + " normals for " +
                         std::to_string(n) + " vertices");
  }
  if (!colors.empty() && colors.size() != n) {
    return Status::Error("ply: " + std::to_string(colors.size()) + " colors for " +
                         std::to_string(n) + " vertices");
  }
  if (!labels.empty() && labels.size() != n) {
    return Status::Error("ply: " + std::to_string(labels.size()) + " labels for " +
                         std::to_string(n) + " vertices");
  }
  for (size_t f = 0; f < triangles.size(); ++f) {
    for (int v : triangles[f]) {
      if (v < 0 || static_cast<size_t>(v) >= n) {
        return Status::Error("ply: face " + std::to_string(f) + " uses vertex " +
                             std::to_string(v) + " but there are " + std::to_string(n) +
                             " vertices");
      }
    }
  }
  return Status::Ok();
}

Status PlyWriteOptions::Check() const {
  if (label_property.empty()) return Status::Error("ply: label_property must not be empty");
  for (char c : label_property) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) {
      return Status::Error("ply: label_property '" + label_property +
                           "' must contain only letters, digits and '_'");
    }
  }
  for (const char* reserved : {"x", "y", "z", "nx", "ny", "nz", "red", "green", "blue"}) {
    if (label_property == reserved) {
      return Status::Error("ply: label_property '" + label_property + "' is a reserved name");
    }
  }
  for (const std::string& comment : comments) {
    if (comment.find_first_of("\r\n") != std::string::npos) {
      return Status::Error("ply: comments must not contain newlines");
    }
  }
  return Status::Ok();
}

namespace {

template <typename T>
void AppendLittleEndian(std::string* out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) {
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
  }
  out->append(bytes, sizeof(T));
}

std::string FloatText(float v) {
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof(buffer), v);
  return std::string(buffer, r.ptr);
}

}  // namespace

Status WritePly(const std::string& path, const PlyMesh& mesh, const PlyWriteOptions& options) {
  SFSAT_RETURN_IF_ERROR(options.Check().WithContext(path));
  SFSAT_RETURN_IF_ERROR(mesh.Check().WithContext(path));
  const bool has_normals = !mesh.normals.empty();
  const bool has_colors = !mesh.colors.empty();
  const bool has_labels = !mesh.labels.empty();
  std::string out;
  out += "ply\n";
  out += options.binary ? "format binary_little_endian 1.0\n" : "format ascii 1.0\n";
  out += "comment written by sfsat\n";
  for (const std::string& c : options.comments) out += "comment " + c + "\n";
  out += "element vertex " + std::to_string(mesh.positions.size()) + "\n";
  out += "property float x\nproperty float y\nproperty float z\n";
  if (has_normals) out += "property float nx\nproperty float ny\nproperty float nz\n";
  if (has_colors) out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (has_labels) out += "property int " + options.label_property + "\n";
  if (!mesh.triangles.empty()) {
    out += "element face " + std::to_string(mesh.triangles.size()) + "\n";
    out += "property list uchar int vertex_indices\n";
  }
  out += "end_header\n";
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    if (options.binary) {
      for (int k = 0; k < 3; ++k) AppendLittleEndian<float>(&out, mesh.positions[i][k]);
      if (has_normals) {
        for (int k = 0; k < 3; ++k) AppendLittleEndian<float>(&out, mesh.normals[i][k]);
      }
      if (has_colors) {
        for (int k = 0; k < 3; ++k) out.push_back(static_cast<char>(mesh.colors[i][k]));
      }
      if (has_labels) AppendLittleEndian<int32_t>(&out, mesh.labels[i]);
    } else {
      out += FloatText(mesh.positions[i].x()) + " " + FloatText(mesh.positions[i].y()) + " " +
             FloatText(mesh.positions[i].z());
      if (has_normals) {
        out += " " + FloatText(mesh.normals[i].x()) + " " + FloatText(mesh.normals[i].y()) + " " +
               FloatText(mesh.normals[i].z());
      }
      if (has_colors) {
        for (int k = 0; k < 3; ++k) {
          out.push_back(' ');
          out += std::to_string(mesh.colors[i][k]);
        }
      }
      if (has_labels) {
        out.push_back(' ');
        out += std::to_string(mesh.labels[i]);
      }
      out += "\n";
    }
  }
  for (const std::array<int, 3>& t : mesh.triangles) {
    if (options.binary) {
      out.push_back(static_cast<char>(3));
      for (int k = 0; k < 3; ++k) AppendLittleEndian<int32_t>(&out, t[k]);
    } else {
      out += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) +
             "\n";
    }
  }
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) return Status::Error(path + ": cannot open for writing");
  file.write(out.data(), static_cast<std::streamsize>(out.size()));
  file.flush();
  if (!file) return Status::Error(path + ": write failed");
  return Status::Ok();
}

namespace {

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

bool ParseType(const std::string& name, PlyType* type) {
  static const std::pair<const char*, PlyType> kTypes[] = {
      {"char", PlyType::kInt8},      {"int8", PlyType::kInt8},       {"uchar", PlyType::kUint8},
      {"uint8", PlyType::kUint8},    {"short", PlyType::kInt16},     {"int16", PlyType::kInt16},
      {"ushort", PlyType::kUint16},  {"uint16", PlyType::kUint16},   {"int", PlyType::kInt32},
      {"int32", PlyType::kInt32},    {"uint", PlyType::kUint32},     {"uint32", PlyType::kUint32},
      {"float", PlyType::kFloat32},  {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
      {"float64", PlyType::kFloat64}};
  for (const auto& [n, t] : kTypes) {
    if (name == n) {
      *type = t;
      return true;
    }
  }
  return false;
}

int TypeSize(PlyType t) {
  switch (t) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 1;
}

bool IsIntegerType(PlyType t) { return t != PlyType::kFloat32 && t != PlyType::kFloat64; }

struct PlyProperty {
  std::string name;
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;  // lists only
  PlyType type = PlyType::kFloat32;
};

struct PlyElement {
  std::string name;
  int64_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyFormat { kAscii, kBinaryLittle, kBinaryBig };

// Reads values of the body one by one, ascii or binary, with bounds checks.
class BodyReader {
 public:
  BodyReader(const std::string& path, const std::string& data, size_t offset, PlyFormat format)
      : path_(path), data_(data), pos_(offset), format_(format) {}

  Status Read(PlyType type, double* value, const std::string& what) {
    if (format_ == PlyFormat::kAscii) return ReadAscii(type, value, what);
    const int size = TypeSize(type);
    if (pos_ + size > data_.size()) {
      return Status::Error(path_ + ": truncated file: data ends while reading " + what);
    }
    unsigned char bytes[8];
    std::memcpy(bytes, data_.data() + pos_, size);
    pos_ += size;
    const bool swap =
        (format_ == PlyFormat::kBinaryBig) != (std::endian::native == std::endian::big);
    if (swap) {
      for (int i = 0; i < size / 2; ++i) std::swap(bytes[i], bytes[size - 1 - i]);
    }
    switch (type) {
      case PlyType::kInt8:
        *value = Load<int8_t>(bytes);
        break;
      case PlyType::kUint8:
        *value = Load<uint8_t>(bytes);
        break;
      case PlyType::kInt16:
        *value = Load<int16_t>(bytes);
        break;
      case PlyType::kUint16:
        *value = Load<uint16_t>(bytes);
        break;
      case PlyType::kInt32:
        *value = Load<int32_t>(bytes);
        break;
      case PlyType::kUint32:
        *value = Load<uint32_t>(bytes);
        break;
      case PlyType::kFloat32:
        *value = Load<float>(bytes);
        break;
      case PlyType::kFloat64:
        *value = Load<double>(bytes);
        break;
    }
    return Status::Ok();
  }

  size_t remaining() const { return data_.size() - pos_; }
  // Trailing bytes after the last element (binary) or tokens (ascii).
  bool AtEnd() {
    if (format_ != PlyFormat::kAscii) return pos_ == data_.size();
    SkipSpace();
    return pos_ == data_.size();
  }

 private:
  template <typename T>
  static double Load(const unsigned char* bytes) {
    T v;
    std::memcpy(&v, bytes, sizeof(T));
    return static_cast<double>(v);
  }

  void SkipSpace() {
    while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) {
      if (data_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  Status ReadAscii(PlyType type, double* value, const std::string& what) {
    SkipSpace();
    if (pos_ >= data_.size()) {
      return Status::Error(path_ + ": truncated file: data ends while reading " + what);
    }
    size_t end = pos_;
    while (end < data_.size() && !std::isspace(static_cast<unsigned char>(data_[end]))) ++end;
    const char* first = data_.data() + pos_;
    const char* last = data_.data() + end;
    std::from_chars_result r;
    if (IsIntegerType(type)) {
      long long v = 0;
      r = std::from_chars(first, last, v);
      *value = static_cast<double>(v);
    } else {
      r = std::from_chars(first, last, *value);
    }
    if (r.ec != std::errc() || r.ptr != last) {
      return Status::Error(path_ + ": body line " + std::to_string(line_) + ": expected a " +
                           (IsIntegerType(type) ? "integer" : "number") + " for " + what +
                           ", got '" + std::string(first, last) + "'");
    }
    pos_ = end;
    return Status::Ok();
  }

  const std::string& path_;
  const std::string& data_;
  size_t pos_;
  PlyFormat format_;
  int line_ = 1;
};

std::vector<std::string> SplitWords(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  std::string w;
  while (in >> w) words.push_back(w);
  return words;
}

}  // namespace

StatusOr<PlyMesh> ReadPly(const std::string& path, const PlyReadOptions& options) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return Status::Error(path + ": cannot open (missing or unreadable file)");
  std::stringstream buffer;
  buffer << file.rdbuf();
  const std::string data = buffer.str();

  // --- Header.
  size_t pos = 0;
  int line_number = 0;
  auto next_line = [&](std::string* line) {
    if (pos >= data.size()) return false;
    size_t end = data.find('\n', pos);
    if (end == std::string::npos) end = data.size();
    *line = data.substr(pos, end - pos);
    if (!line->empty() && line->back() == '\r') line->pop_back();
    pos = std::min(end + 1, data.size() + 1);
    ++line_number;
    return true;
  };
  std::string line;
  if (!next_line(&line) || line != "ply") {
    return Status::Error(path + ": not a PLY file (the first line must be 'ply')");
  }
  PlyFormat format = PlyFormat::kAscii;
  bool have_format = false, have_end = false;
  std::vector<PlyElement> elements;
  while (next_line(&line)) {
    const std::string where = path + ": header line " + std::to_string(line_number);
    const std::vector<std::string> w = SplitWords(line);
    if (w.empty()) continue;
    if (w[0] == "end_header") {
      have_end = true;
      break;
    }
    if (w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format") {
      if (w.size() != 3 || w[2] != "1.0")
        return Status::Error(where + ": expected 'format <type> 1.0'");
      if (w[1] == "ascii") {
        format = PlyFormat::kAscii;
      } else if (w[1] == "binary_little_endian") {
        format = PlyFormat::kBinaryLittle;
      } else if (w[1] == "binary_big_endian") {
        format = PlyFormat::kBinaryBig;
      } else {
        return Status::Error(where + ": unknown format '" + w[1] + "'");
      }
      have_format = true;
    } else if (w[0] == "element") {
      if (w.size() != 3) return Status::Error(where + ": expected 'element <name> <count>'");
      PlyElement element;
      element.name = w[1];
      const auto r = std::from_chars(w[2].data(), w[2].data() + w[2].size(), element.count);
      if (r.ec != std::errc() || r.ptr != w[2].data() + w[2].size() || element.count < 0) {
        return Status::Error(where + ": bad element count '" + w[2] + "'");
      }
      elements.push_back(element);
    } else if (w[0] == "property") {
      if (elements.empty()) return Status::Error(where + ": property before any element");
      PlyProperty p;
      if (w.size() == 5 && w[1] == "list") {
        p.is_list = true;
        if (!ParseType(w[2], &p.count_type) || !IsIntegerType(p.count_type)) {
          return Status::Error(where + ": bad list count type '" + w[2] + "'");
        }
        if (!ParseType(w[3], &p.type))
          return Status::Error(where + ": bad property type '" + w[3] + "'");
        p.name = w[4];
      } else if (w.size() == 3 && w[1] != "list") {
        if (!ParseType(w[1], &p.type))
          return Status::Error(where + ": bad property type '" + w[1] + "'");
        p.name = w[2];
      } else {
        return Status::Error(where +
                             ": expected 'property <type> <name>' or 'property list "
                             "<count type> <type> <name>'");
      }
      elements.back().properties.push_back(p);
    } else {
      return Status::Error(where + ": unknown header keyword '" + w[0] + "'");
    }
  }
  if (!have_end) return Status::Error(path + ": truncated header (no 'end_header')");
  if (!have_format) return Status::Error(path + ": header has no 'format' line");

  // --- Which properties carry what.
  const PlyElement* vertex = nullptr;
  for (const PlyElement& e : elements) {
    if (e.name == "vertex") vertex = &e;
  }
  if (vertex == nullptr) return Status::Error(path + ": no 'element vertex'");
  auto find = [&](const PlyElement& e, const std::string& name) {
    for (size_t i = 0; i < e.properties.size(); ++i) {
      if (e.properties[i].name == name) return static_cast<int>(i);
    }
    return -1;
  };
  const int ix = find(*vertex, "x"), iy = find(*vertex, "y"), iz = find(*vertex, "z");
  if (ix < 0 || iy < 0 || iz < 0) return Status::Error(path + ": vertex element lacks x, y or z");
  const int inx = find(*vertex, "nx"), iny = find(*vertex, "ny"), inz = find(*vertex, "nz");
  const bool has_normals = inx >= 0 && iny >= 0 && inz >= 0;
  const int ir = find(*vertex, "red"), ig = find(*vertex, "green"), ib = find(*vertex, "blue");
  const bool has_colors = ir >= 0 && ig >= 0 && ib >= 0;
  int ilabel = -1;
  for (const std::string& name : options.label_properties) {
    ilabel = find(*vertex, name);
    if (ilabel >= 0) break;
  }
  for (int i : {ix, iy, iz, inx, iny, inz, ir, ig, ib, ilabel}) {
    if (i >= 0 && vertex->properties[i].is_list) {
      return Status::Error(path + ": vertex property '" + vertex->properties[i].name +
                           "' must be a scalar, not a list");
    }
  }
  if (ilabel >= 0 && !IsIntegerType(vertex->properties[ilabel].type)) {
    return Status::Error(path + ": vertex property '" + vertex->properties[ilabel].name +
                         "' (label) must have an integer type");
  }

  // --- Body.
  const size_t body_start = std::min(pos, data.size());
  BodyReader reader(path, data, body_start, format);
  // Reject counts the file cannot possibly hold before allocating for them.
  for (const PlyElement& e : elements) {
    int64_t min_bytes = 0;
    for (const PlyProperty& p : e.properties)
      min_bytes += p.is_list ? TypeSize(p.count_type) : TypeSize(p.type);
    if (format == PlyFormat::kAscii) min_bytes = static_cast<int64_t>(e.properties.size()) * 2;
    if (min_bytes > 0 && e.count > static_cast<int64_t>(data.size() - body_start) / min_bytes + 1) {
      return Status::Error(path + ": truncated file: element '" + e.name + "' declares " +
                           std::to_string(e.count) + " entries but the file is too short");
    }
  }
  PlyMesh mesh;
  std::vector<int> polygon;
  for (const PlyElement& e : elements) {
    const bool is_vertex = &e == vertex;
    const bool is_face = e.name == "face";
    int iface = -1;
    if (is_face) {
      iface = find(e, "vertex_indices");
      if (iface < 0) iface = find(e, "vertex_index");
      if (iface < 0 || !e.properties[iface].is_list) {
        return Status::Error(path + ": face element lacks a 'vertex_indices' list");
      }
    }
    if (is_vertex) {
      mesh.positions.resize(e.count);
      if (has_normals) mesh.normals.resize(e.count);
      if (has_colors) mesh.colors.resize(e.count);
      if (ilabel >= 0) mesh.labels.resize(e.count);
    }
    std::vector<double> values(e.properties.size());
    for (int64_t n = 0; n < e.count; ++n) {
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const PlyProperty& p = e.properties[k];
        const std::string what = e.name + " " + std::to_string(n) + " property '" + p.name + "'";
        if (!p.is_list) {
          SFSAT_RETURN_IF_ERROR(reader.Read(p.type, &values[k], what));
          continue;
        }
        double count_value = 0;
        SFSAT_RETURN_IF_ERROR(reader.Read(p.count_type, &count_value, what + " (list count)"));
        if (count_value < 0 || count_value > 1e6) {
          return Status::Error(path + ": " + what + ": bad list length " +
                               std::to_string(count_value));
        }
        const int count = static_cast<int>(count_value);
        if (static_cast<int>(k) == iface) polygon.assign(count, 0);
        for (int c = 0; c < count; ++c) {
          double v = 0;
          SFSAT_RETURN_IF_ERROR(reader.Read(p.type, &v, what));
          if (static_cast<int>(k) == iface) {
            if (v != std::floor(v) || v < 0 || v >= static_cast<double>(mesh.positions.size()) ||
                vertex == nullptr) {
              return Status::Error(path + ": face " + std::to_string(n) + ": vertex index " +
                                   std::to_string(static_cast<long long>(v)) +
                                   " out of range [0, " + std::to_string(mesh.positions.size()) +
                                   ")");
            }
            polygon[c] = static_cast<int>(v);
          }
        }
        if (static_cast<int>(k) == iface) {
          if (count < 3) {
            return Status::Error(path + ": face " + std::to_string(n) + " has " +
                                 std::to_string(count) + " corners (expected at least 3)");
          }
          for (int c = 1; c + 1 < count; ++c) {
            mesh.triangles.push_back({polygon[0], polygon[c], polygon[c + 1]});
          }
        }
      }
      if (is_vertex) {
        mesh.positions[n] =
            Eigen::Vector3f(static_cast<float>(values[ix]), static_cast<float>(values[iy]),
                            static_cast<float>(values[iz]));
        if (has_normals) {
          mesh.normals[n] =
              Eigen::Vector3f(static_cast<float>(values[inx]), static_cast<float>(values[iny]),
                              static_cast<float>(values[inz]));
        }
        if (has_colors) {
          for (int c = 0; c < 3; ++c) {
            const int index = c == 0 ? ir : (c == 1 ? ig : ib);
            double v = values[index];
            // Float colors in [0, 1] (some tools write them) scale to 8 bits.
            if (!IsIntegerType(vertex->properties[index].type)) v = std::round(v * 255.0);
            mesh.colors[n][c] = static_cast<uint8_t>(std::clamp(v, 0.0, 255.0));
          }
        }
        if (ilabel >= 0) {
          const double v = values[ilabel];
          if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
            return Status::Error(path + ": vertex " + std::to_string(n) +
                                 ": label out of int range");
          }
          mesh.labels[n] = static_cast<int>(v);
        }
      }
    }
    if (is_face && vertex != nullptr && &e < vertex) {
      return Status::Error(path + ": the face element must come after the vertex element");
    }
  }
  if (!reader.AtEnd() && format == PlyFormat::kAscii) {
    return Status::Error(path + ": unexpected data after the last element");
  }
  return mesh;
}

}  // namespace sfsat
