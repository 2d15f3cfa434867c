// CSV tables of the on-disk formats (gt/*.csv, the tracking output): writing numbers
// that read back bit-exactly, and reading with errors that name the place.
//
// The files are plain comma-separated text: one header line, then rows; no quoting
// (fields that could hold a comma, quote or newline are rejected at write time, see
// IsCsvSafe). Numbers are written as the shortest text that reads back to the same
// double (std::to_chars) and read with std::from_chars, so a write/read round trip
// is bit-exact. Every reader error reads "file:line:column (column name): what was
// expected", with 1-based line and column numbers.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/util/status.h"

namespace sfsat {

// Shortest text that reads back to the same double ("0.1", "1e-07", "-0").
std::string FormatShortest(double value);
// True when the text can be a CSV field as is: no comma, double quote or line break.
bool IsCsvSafe(const std::string& text);
// Splits a line at every comma (no quoting): "a,,b" -> {"a", "", "b"}.
std::vector<std::string> SplitCsvLine(const std::string& line);

// A CSV file read whole, then taken apart row by row.
class CsvTable {
 public:
  // Reads path and checks that its first line is exactly `header` (a trailing "\r" is
  // ignored). Trailing empty lines are dropped; an empty line inside the table is
  // a row with the wrong field count.
  static StatusOr<CsvTable> Open(const std::string& path, const std::string& header);

  int num_rows() const { return static_cast<int>(rows_.size()); }
  const std::string& path() const { return path_; }
  const std::vector<std::string>& columns() const { return columns_; }

  // Splits row r (0-based, after the header) and checks the field count.
  StatusOr<std::vector<std::string>> Row(int r) const;
  // "file:line:column (name)" for row r, field c (both 0-based).
  std::string Where(int r, int c) const;

  // Field c of row r as a finite double.
  StatusOr<double> Number(int r, const std::vector<std::string>& fields, int c) const;
  // Field c as an integer in [min_value, max_value].
  StatusOr<long long> Integer(int r, const std::vector<std::string>& fields, int c,
                              long long min_value, long long max_value) const;
  // Field c must be exactly `expected`.
  Status Expect(int r, const std::vector<std::string>& fields, int c,
                const std::string& expected) const;
  // Fields c..c+3 as a quaternion (w, x, y, z) with |norm - 1| <= 1e-6, returned as
  // read (not renormalised, so round trips stay bit-exact).
  StatusOr<Eigen::Quaterniond> Quaternion(int r, const std::vector<std::string>& fields,
                                          int c) const;
  // Fields c..c+2 as a finite 3-vector.
  StatusOr<Eigen::Vector3d> Vector(int r, const std::vector<std::string>& fields, int c) const;

 private:
  std::string path_;
  std::vector<std::string> columns_;
  std::vector<std::string> rows_;
};

}  // namespace sfsat
