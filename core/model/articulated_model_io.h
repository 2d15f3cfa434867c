// Reading and writing the articulated model directory, format v1
// (core/model/articulated_model.h, docs/model_format.md).
#pragma once

#include <string>

#include "core/model/articulated_model.h"
#include "core/util/status.h"

namespace sfsat {

// Validates the model, then writes model.json, points.ply, intri.yml, extri.yml,
// images/<cam>.png and masks/<cam>.png into dir (created if needed; existing files
// are overwritten), and the completion marker sfsat_output.json of kind "model"
// last (core/io/output_folder.h); the old marker is removed first, so a folder
// whose writing fails reads as incomplete. Commands write into an OutputFolder's
// staging folder, so the target is replaced as a whole.
Status WriteArticulatedModel(const std::string& dir, const ArticulatedModel& model);

// Reads and validates a model directory; refuses one without a complete marker
// ("m: incomplete model folder ..."). Errors name the file and the field, e.g.
//   "m/model.json: field 'joints[2].type': expected \"ball\" or \"hinge\"".
StatusOr<ArticulatedModel> ReadArticulatedModel(const std::string& dir);

}  // namespace sfsat
