#include "core/io/csv_table.h"

#include <charconv>
#include <cmath>
#include <fstream>

#include "core/io/text_file.h"

namespace sfsat {

std::string FormatShortest(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

bool IsCsvSafe(const std::string& text) {
  return text.find_first_of(",\"\n\r") == std::string::npos;
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    fields.push_back(
        line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

StatusOr<CsvTable> CsvTable::Open(const std::string& path, const std::string& header) {
  SFSAT_RETURN_IF_ERROR(CheckNotSpecialFile(path));
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(path + ": cannot open (missing or unreadable file)");
  CsvTable table;
  table.path_ = path;
  std::string line;
  if (!std::getline(in, line)) return Status::Error(path + ":1: empty file (expected a header)");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  table.columns_ = SplitCsvLine(header);
  if (line != header) {
    // Name the first column that differs, so a long header's typo is easy to find.
    const std::vector<std::string> got = SplitCsvLine(line);
    size_t c = 0;
    while (c < got.size() && c < table.columns_.size() && got[c] == table.columns_[c]) ++c;
    std::string detail;
    if (c < table.columns_.size()) {
      detail = "column " + std::to_string(c + 1) + " should be '" + table.columns_[c] + "'" +
               (c < got.size() ? ", got '" + got[c] + "'" : ", missing");
    } else {
      detail = "extra columns after '" + table.columns_.back() + "'";
    }
    return Status::Error(path + ":1: unexpected header '" + line + "' (expected '" + header +
                         "'; " + detail + ")");
  }
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    table.rows_.push_back(line);
  }
  while (!table.rows_.empty() && table.rows_.back().empty()) table.rows_.pop_back();
  return table;
}

StatusOr<std::vector<std::string>> CsvTable::Row(int r) const {
  std::vector<std::string> fields = SplitCsvLine(rows_[r]);
  if (fields.size() != columns_.size()) {
    return Status::Error(Where(r, 0) + ": expected " + std::to_string(columns_.size()) +
                         " comma-separated fields, got " + std::to_string(fields.size()));
  }
  return fields;
}

std::string CsvTable::Where(int r, int c) const {
  return path_ + ":" + std::to_string(r + 2) + ":" + std::to_string(c + 1) +
         (c < static_cast<int>(columns_.size()) ? " (" + columns_[c] + ")" : "");
}

StatusOr<double> CsvTable::Number(int r, const std::vector<std::string>& fields, int c) const {
  const std::string& s = fields[c];
  double value = 0;
  const auto result = std::from_chars(s.data(), s.data() + s.size(), value);
  if (s.empty() || result.ec != std::errc() || result.ptr != s.data() + s.size() ||
      !std::isfinite(value)) {
    return Status::Error(Where(r, c) + ": expected a finite number, got '" + s + "'");
  }
  return value;
}

StatusOr<long long> CsvTable::Integer(int r, const std::vector<std::string>& fields, int c,
                                      long long min_value, long long max_value) const {
  const std::string& s = fields[c];
  long long value = 0;
  const auto result = std::from_chars(s.data(), s.data() + s.size(), value);
  if (s.empty() || result.ec != std::errc() || result.ptr != s.data() + s.size() ||
      value < min_value || value > max_value) {
    return Status::Error(Where(r, c) + ": expected an integer in [" + std::to_string(min_value) +
                         ", " + std::to_string(max_value) + "], got '" + s + "'");
  }
  return value;
}

Status CsvTable::Expect(int r, const std::vector<std::string>& fields, int c,
                        const std::string& expected) const {
  if (fields[c] != expected) {
    return Status::Error(Where(r, c) + ": expected '" + expected + "', got '" + fields[c] + "'");
  }
  return Status::Ok();
}

StatusOr<Eigen::Quaterniond> CsvTable::Quaternion(int r, const std::vector<std::string>& fields,
                                                  int c) const {
  double q[4];
  for (int k = 0; k < 4; ++k) {
    SFSAT_ASSIGN_OR_RETURN(q[k], Number(r, fields, c + k));
  }
  const Eigen::Quaterniond out(q[0], q[1], q[2], q[3]);
  if (std::abs(out.norm() - 1.0) > 1e-6) {
    return Status::Error(Where(r, c) + ": quaternion (w, x, y, z) is not unit (norm " +
                         std::to_string(out.norm()) + ")");
  }
  return out;
}

StatusOr<Eigen::Vector3d> CsvTable::Vector(int r, const std::vector<std::string>& fields,
                                           int c) const {
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) {
    SFSAT_ASSIGN_OR_RETURN(v[k], Number(r, fields, c + k));
  }
  return v;
}

}  // namespace sfsat
