// The model's structure as JSON: parts, joints, end sites, torso pivot and DOF
// layout, written and read the same way by model.json (docs/model_format.md) and
// track.json (docs/track_format.md), so the two formats cannot drift.
//
//   "parts":  [{"id", "name", "parent"}],
//   "joints": [{"role", "child_part", ["parent_part",] "type", "position_m",
//               "hinge_axis" (hinges)}],
//   "torso_pivot_m": [x, y, z],
//   "end_sites": [{"role", "part", "position_m"}]   (optional when reading),
//   "dof_layout": [{"name", "offset", "size"}], ["num_dof"]
// The DOF layout (and num_dof) are derived from the joints; readers check that the
// stored copies agree. Errors: "<file>: field '<path>': expected ...", and the
// ArticulatedModel::Validate() rules prefixed with the file.
#pragma once

#include <nlohmann/json.hpp>

#include "core/io/json_fields.h"
#include "core/model/articulated_model.h"

namespace sfsat {

struct ModelStructureJsonOptions {
  // Joints also carry "parent_part" (the parent of their child part): track.json.
  bool joint_parent_part = false;
  // A top-level "num_dof" beside the layout: model.json.
  bool num_dof = false;
};

// Adds the fields above to `out` (an object). The structure should validate.
void AddModelStructureJson(const ArticulatedModel& structure,
                           const ModelStructureJsonOptions& options, nlohmann::json* out);

// Reads the fields above from `j` into structure->parts, joints, end_sites and
// torso_pivot_in_reference_m, and validates them (ArticulatedModel::Validate of the
// structure alone: no points or images).
Status ParseModelStructureJson(const JsonFieldReader& reader, const nlohmann::json& j,
                               const ModelStructureJsonOptions& options,
                               ArticulatedModel* structure);

}  // namespace sfsat
