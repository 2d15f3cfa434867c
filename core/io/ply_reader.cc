#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/io/ply.h"
#include "core/io/text_file.h"

namespace sfsat {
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

// The header: format, elements and their properties, and where the body starts.
struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  size_t body_start = 0;
};

// Header lines one by one ('\n' or "\r\n" endings), counting them for messages.
class HeaderLines {
 public:
  explicit HeaderLines(const std::string& data) : data_(data) {}

  bool Next(std::string* line) {
    if (pos_ >= data_.size()) return false;
    size_t end = data_.find('\n', pos_);
    if (end == std::string::npos) end = data_.size();
    *line = data_.substr(pos_, end - pos_);
    if (!line->empty() && line->back() == '\r') line->pop_back();
    pos_ = std::min(end + 1, data_.size() + 1);
    ++line_number_;
    return true;
  }
  int line_number() const { return line_number_; }
  // The first byte after the lines read so far.
  size_t position() const { return std::min(pos_, data_.size()); }

 private:
  const std::string& data_;
  size_t pos_ = 0;
  int line_number_ = 0;
};

// "format <type> 1.0".
Status ParseFormatLine(const std::string& where, const std::vector<std::string>& w,
                       PlyFormat* format) {
  if (w.size() != 3 || w[2] != "1.0")
    return Status::Error(where + ": expected 'format <type> 1.0'");
  if (w[1] == "ascii") {
    *format = PlyFormat::kAscii;
  } else if (w[1] == "binary_little_endian") {
    *format = PlyFormat::kBinaryLittle;
  } else if (w[1] == "binary_big_endian") {
    *format = PlyFormat::kBinaryBig;
  } else {
    return Status::Error(where + ": unknown format '" + w[1] + "'");
  }
  return Status::Ok();
}

// "element <name> <count>".
Status ParseElementLine(const std::string& where, const std::vector<std::string>& w,
                        PlyElement* element) {
  if (w.size() != 3) return Status::Error(where + ": expected 'element <name> <count>'");
  element->name = w[1];
  const auto r = std::from_chars(w[2].data(), w[2].data() + w[2].size(), element->count);
  if (r.ec != std::errc() || r.ptr != w[2].data() + w[2].size() || element->count < 0) {
    return Status::Error(where + ": bad element count '" + w[2] + "'");
  }
  return Status::Ok();
}

// "property <type> <name>" or "property list <count type> <type> <name>".
Status ParsePropertyLine(const std::string& where, const std::vector<std::string>& w,
                         PlyProperty* p) {
  if (w.size() == 5 && w[1] == "list") {
    p->is_list = true;
    if (!ParseType(w[2], &p->count_type) || !IsIntegerType(p->count_type)) {
      return Status::Error(where + ": bad list count type '" + w[2] + "'");
    }
    if (!ParseType(w[3], &p->type))
      return Status::Error(where + ": bad property type '" + w[3] + "'");
    p->name = w[4];
  } else if (w.size() == 3 && w[1] != "list") {
    if (!ParseType(w[1], &p->type))
      return Status::Error(where + ": bad property type '" + w[1] + "'");
    p->name = w[2];
  } else {
    return Status::Error(where +
                         ": expected 'property <type> <name>' or 'property list "
                         "<count type> <type> <name>'");
  }
  return Status::Ok();
}

StatusOr<PlyHeader> ReadHeader(const std::string& path, const std::string& data) {
  HeaderLines lines(data);
  std::string line;
  if (!lines.Next(&line) || line != "ply") {
    return Status::Error(path + ": not a PLY file (the first line must be 'ply')");
  }
  PlyHeader header;
  bool have_format = false, have_end = false;
  while (lines.Next(&line)) {
    const std::string where = path + ": header line " + std::to_string(lines.line_number());
    const std::vector<std::string> w = SplitWords(line);
    if (w.empty()) continue;
    if (w[0] == "end_header") {
      have_end = true;
      break;
    }
    if (w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format") {
      SFSAT_RETURN_IF_ERROR(ParseFormatLine(where, w, &header.format));
      have_format = true;
    } else if (w[0] == "element") {
      PlyElement element;
      SFSAT_RETURN_IF_ERROR(ParseElementLine(where, w, &element));
      header.elements.push_back(element);
    } else if (w[0] == "property") {
      if (header.elements.empty()) return Status::Error(where + ": property before any element");
      PlyProperty p;
      SFSAT_RETURN_IF_ERROR(ParsePropertyLine(where, w, &p));
      header.elements.back().properties.push_back(p);
    } else {
      return Status::Error(where + ": unknown header keyword '" + w[0] + "'");
    }
  }
  if (!have_end) return Status::Error(path + ": truncated header (no 'end_header')");
  if (!have_format) return Status::Error(path + ": header has no 'format' line");
  header.body_start = lines.position();
  return header;
}

// Index of the property `name` of `e`, -1 when absent.
int FindProperty(const PlyElement& e, const std::string& name) {
  for (size_t i = 0; i < e.properties.size(); ++i) {
    if (e.properties[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

// Which vertex properties carry what (-1: absent).
struct VertexLayout {
  int element = -1;  // index of the vertex element
  int x = -1, y = -1, z = -1;
  int nx = -1, ny = -1, nz = -1;
  int red = -1, green = -1, blue = -1;
  int label = -1;
  bool has_normals = false, has_colors = false;
};

StatusOr<VertexLayout> FindVertexLayout(const std::string& path, const PlyHeader& header,
                                        const PlyReadOptions& options) {
  VertexLayout layout;
  for (size_t i = 0; i < header.elements.size(); ++i) {
    if (header.elements[i].name == "vertex") layout.element = static_cast<int>(i);
  }
  if (layout.element < 0) return Status::Error(path + ": no 'element vertex'");
  const PlyElement& vertex = header.elements[layout.element];
  layout.x = FindProperty(vertex, "x"), layout.y = FindProperty(vertex, "y");
  layout.z = FindProperty(vertex, "z");
  if (layout.x < 0 || layout.y < 0 || layout.z < 0) {
    return Status::Error(path + ": vertex element lacks x, y or z");
  }
  layout.nx = FindProperty(vertex, "nx"), layout.ny = FindProperty(vertex, "ny");
  layout.nz = FindProperty(vertex, "nz");
  layout.has_normals = layout.nx >= 0 && layout.ny >= 0 && layout.nz >= 0;
  layout.red = FindProperty(vertex, "red"), layout.green = FindProperty(vertex, "green");
  layout.blue = FindProperty(vertex, "blue");
  layout.has_colors = layout.red >= 0 && layout.green >= 0 && layout.blue >= 0;
  for (const std::string& name : options.label_properties) {
    layout.label = FindProperty(vertex, name);
    if (layout.label >= 0) break;
  }
  for (int i : {layout.x, layout.y, layout.z, layout.nx, layout.ny, layout.nz, layout.red,
                layout.green, layout.blue, layout.label}) {
    if (i >= 0 && vertex.properties[i].is_list) {
      return Status::Error(path + ": vertex property '" + vertex.properties[i].name +
                           "' must be a scalar, not a list");
    }
  }
  if (layout.label >= 0 && !IsIntegerType(vertex.properties[layout.label].type)) {
    return Status::Error(path + ": vertex property '" + vertex.properties[layout.label].name +
                         "' (label) must have an integer type");
  }
  return layout;
}

// Rejects counts the file cannot possibly hold, before allocating for them, and
// entries that hold nothing (an element without properties: a huge count of them
// would take as long to step through as it says, and they carry no data).
Status CheckElementCounts(const std::string& path, const PlyHeader& header, size_t data_size) {
  for (const PlyElement& e : header.elements) {
    if (e.properties.empty() && e.count > 0) {
      return Status::Error(path + ": element '" + e.name + "' declares " + std::to_string(e.count) +
                           " entries but no properties; expected at least one property");
    }
    int64_t min_bytes = 0;
    for (const PlyProperty& p : e.properties)
      min_bytes += p.is_list ? TypeSize(p.count_type) : TypeSize(p.type);
    if (header.format == PlyFormat::kAscii) {
      min_bytes = static_cast<int64_t>(e.properties.size()) * 2;
    }
    if (min_bytes > 0 &&
        e.count > static_cast<int64_t>(data_size - header.body_start) / min_bytes + 1) {
      return Status::Error(path + ": truncated file: element '" + e.name + "' declares " +
                           std::to_string(e.count) + " entries but the file is too short");
    }
  }
  return Status::Ok();
}

// Reads the list property `p` of entry n; when it is the face list, its
// polygon goes into mesh->triangles as a fan.
Status ReadList(const std::string& path, const PlyProperty& p, int64_t n, bool is_face_list,
                const std::string& what, BodyReader* reader, std::vector<int>* polygon,
                PlyMesh* mesh) {
  double count_value = 0;
  SFSAT_RETURN_IF_ERROR(reader->Read(p.count_type, &count_value, what + " (list count)"));
  if (count_value < 0 || count_value > 1e6) {
    return Status::Error(path + ": " + what + ": bad list length " + std::to_string(count_value));
  }
  const int count = static_cast<int>(count_value);
  if (is_face_list) polygon->assign(count, 0);
  for (int c = 0; c < count; ++c) {
    double v = 0;
    SFSAT_RETURN_IF_ERROR(reader->Read(p.type, &v, what));
    if (is_face_list) {
      if (v != std::floor(v) || v < 0 || v >= static_cast<double>(mesh->positions.size())) {
        return Status::Error(path + ": face " + std::to_string(n) + ": vertex index " +
                             std::to_string(static_cast<long long>(v)) + " out of range [0, " +
                             std::to_string(mesh->positions.size()) + ")");
      }
      (*polygon)[c] = static_cast<int>(v);
    }
  }
  if (is_face_list) {
    if (count < 3) {
      return Status::Error(path + ": face " + std::to_string(n) + " has " + std::to_string(count) +
                           " corners (expected at least 3)");
    }
    for (int c = 1; c + 1 < count; ++c) {
      mesh->triangles.push_back({(*polygon)[0], (*polygon)[c], (*polygon)[c + 1]});
    }
  }
  return Status::Ok();
}

// Stores vertex n from its property values.
Status StoreVertex(const std::string& path, const PlyElement& vertex, const VertexLayout& layout,
                   int64_t n, const std::vector<double>& values, PlyMesh* mesh) {
  mesh->positions[n] =
      Eigen::Vector3f(static_cast<float>(values[layout.x]), static_cast<float>(values[layout.y]),
                      static_cast<float>(values[layout.z]));
  if (layout.has_normals) {
    mesh->normals[n] = Eigen::Vector3f(static_cast<float>(values[layout.nx]),
                                       static_cast<float>(values[layout.ny]),
                                       static_cast<float>(values[layout.nz]));
  }
  if (layout.has_colors) {
    for (int c = 0; c < 3; ++c) {
      const int index = c == 0 ? layout.red : (c == 1 ? layout.green : layout.blue);
      double v = values[index];
      // Float colors in [0, 1] (some tools write them) scale to 8 bits.
      if (!IsIntegerType(vertex.properties[index].type)) v = std::round(v * 255.0);
      mesh->colors[n][c] = static_cast<uint8_t>(std::clamp(v, 0.0, 255.0));
    }
  }
  if (layout.label >= 0) {
    const double v = values[layout.label];
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
      return Status::Error(path + ": vertex " + std::to_string(n) + ": label out of int range");
    }
    mesh->labels[n] = static_cast<int>(v);
  }
  return Status::Ok();
}

// Reads every entry of element `index`: vertices into the mesh's vertex
// arrays, face lists into its triangles, other elements skipped.
Status ReadElement(const std::string& path, const PlyHeader& header, int index,
                   const VertexLayout& layout, BodyReader* reader, PlyMesh* mesh) {
  const PlyElement& e = header.elements[index];
  const bool is_vertex = index == layout.element;
  const bool is_face = e.name == "face";
  int face_list = -1;
  if (is_face) {
    face_list = FindProperty(e, "vertex_indices");
    if (face_list < 0) face_list = FindProperty(e, "vertex_index");
    if (face_list < 0 || !e.properties[face_list].is_list) {
      return Status::Error(path + ": face element lacks a 'vertex_indices' list");
    }
  }
  if (is_vertex) {
    mesh->positions.resize(e.count);
    if (layout.has_normals) mesh->normals.resize(e.count);
    if (layout.has_colors) mesh->colors.resize(e.count);
    if (layout.label >= 0) mesh->labels.resize(e.count);
  }
  std::vector<double> values(e.properties.size());
  std::vector<int> polygon;
  for (int64_t n = 0; n < e.count; ++n) {
    for (size_t k = 0; k < e.properties.size(); ++k) {
      const PlyProperty& p = e.properties[k];
      const std::string what = e.name + " " + std::to_string(n) + " property '" + p.name + "'";
      if (!p.is_list) {
        SFSAT_RETURN_IF_ERROR(reader->Read(p.type, &values[k], what));
        continue;
      }
      SFSAT_RETURN_IF_ERROR(
          ReadList(path, p, n, static_cast<int>(k) == face_list, what, reader, &polygon, mesh));
    }
    if (is_vertex) SFSAT_RETURN_IF_ERROR(StoreVertex(path, e, layout, n, values, mesh));
  }
  if (is_face && index < layout.element) {
    return Status::Error(path + ": the face element must come after the vertex element");
  }
  return Status::Ok();
}

}  // namespace

StatusOr<PlyMesh> ReadPly(const std::string& path, const PlyReadOptions& options) {
  SFSAT_RETURN_IF_ERROR(CheckNotSpecialFile(path));
  std::ifstream file(path, std::ios::binary);
  if (!file) return Status::Error(path + ": cannot open (missing or unreadable file)");
  std::stringstream buffer;
  buffer << file.rdbuf();
  const std::string data = buffer.str();

  SFSAT_ASSIGN_OR_RETURN(const PlyHeader header, ReadHeader(path, data));
  SFSAT_ASSIGN_OR_RETURN(const VertexLayout layout, FindVertexLayout(path, header, options));
  SFSAT_RETURN_IF_ERROR(CheckElementCounts(path, header, data.size()));
  BodyReader reader(path, data, header.body_start, header.format);
  PlyMesh mesh;
  for (int i = 0; i < static_cast<int>(header.elements.size()); ++i) {
    SFSAT_RETURN_IF_ERROR(ReadElement(path, header, i, layout, &reader, &mesh));
  }
  if (!reader.AtEnd() && header.format == PlyFormat::kAscii) {
    return Status::Error(path + ": unexpected data after the last element");
  }
  return mesh;
}

}  // namespace sfsat
