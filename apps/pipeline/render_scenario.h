// Rendering scenarios and suites: the glue between scenarios/ and renderer/.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/util/status.h"
#include "renderer/sequence/render_sequence.h"

namespace sfsat {

// Command-line overrides of a scenario, for quick runs (the flags:
// apps/command_flags.h). Unset = keep the scenario's.
struct RenderOverrides {
  std::optional<int> frames;
  std::optional<int> cameras;
  std::string size;  // "WxH"
  std::string backend = "osmesa";
  std::optional<std::string> noise;
  std::optional<uint64_t> seed;
  int contact_sheet_frame = -1;
  int posed_mesh_every = 1;
  int msaa = 1;  // RenderOptions::color_samples (off by default, see there)
  bool quiet = false;
  // Replace a non-empty output folder that is not an earlier output of this kind
  // (core/io/output_folder.h).
  bool force = false;
};

// Both write their output folder as a whole (core/io/output_folder.h): into a
// staging folder beside out_dir, renamed over it once complete. A scenario's
// folder is a "sequence" output; a suite's folder is a "suite" output holding one
// sequence folder per scenario, named after the scenario (a plain file name,
// unique within the suite).
struct RenderedSequence {
  std::string name;
  std::string dir;
  SequenceRenderSummary summary;
};

StatusOr<RenderedSequence> RenderScenarioByName(const std::string& name_or_path,
                                                const std::string& out_dir,
                                                const RenderOverrides& overrides);
StatusOr<std::vector<RenderedSequence>> RenderSuite(const std::string& name_or_path,
                                                    const std::string& out_dir,
                                                    const RenderOverrides& overrides);

}  // namespace sfsat
