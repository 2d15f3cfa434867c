#include "apps/pipeline/initial_state.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/io/text_file.h"

namespace sfsat {

StatusOr<std::vector<double>> ReadInitialState(const std::string& path) {
  SFSAT_RETURN_IF_ERROR(CheckNotSpecialFile(path));
  std::ifstream in(path);
  if (!in) return Status::Error(path + ": cannot open the initial state");
  std::string line;
  std::vector<std::string> rows;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty()) rows.push_back(line);
  }
  if (rows.empty()) return Status::Error(path + ": empty file, expected a state row");
  // A state.csv has a header starting with "frame"; take its first data row and
  // drop the frame column. Otherwise the file is one row of values.
  size_t row = 0;
  bool drop_first = false;
  if (rows[0].rfind("frame", 0) == 0) {
    if (rows.size() < 2) return Status::Error(path + ":2: expected a state row after the header");
    row = 1;
    drop_first = true;
  }
  std::vector<double> values;
  std::stringstream ss(rows[row]);
  std::string cell;
  int column = 0;
  while (std::getline(ss, cell, ',')) {
    ++column;
    if (drop_first && column == 1) continue;
    try {
      size_t used = 0;
      values.push_back(std::stod(cell, &used));
      if (used != cell.size()) throw std::invalid_argument(cell);
    } catch (const std::exception&) {
      return Status::Error(path + ":" + std::to_string(row + 1) + ":" + std::to_string(column) +
                           ": expected a number, got '" + cell + "'");
    }
    if (!std::isfinite(values.back())) {
      return Status::Error(path + ":" + std::to_string(row + 1) + ":" + std::to_string(column) +
                           ": the initial state holds a non-finite value '" + cell +
                           "'; expected a finite number");
    }
  }
  return values;
}

}  // namespace sfsat
