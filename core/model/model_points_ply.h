// points.ply of an articulated model, through core/io/ply.h: one vertex per model
// point with float x, y, z (metres, reference frame), uchar red, green, blue (RGB)
// and int part (the part id). Any file core/io/ply.h reads is accepted as long as
// it has vertex colors and a "part" (or "label") property; faces are ignored.
#pragma once

#include <string>
#include <vector>

#include "core/model/articulated_model.h"
#include "core/util/status.h"

namespace sfsat {

Status WriteModelPointsPly(const std::string& path, const std::vector<ModelPoint>& points);
// Errors name the file and what is missing or wrong.
StatusOr<std::vector<ModelPoint>> ReadModelPointsPly(const std::string& path);

}  // namespace sfsat
