// Building the model of a subject folder as `sfsat model build` and `sfsat demo`
// run it: the folder's sequences checked, read one at a time, the model built
// (tracker/model/subject_model.h) and written through a staging folder
// (core/io/output_folder.h) with modeling/ beside it.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/util/status.h"
#include "tracker/model/subject_model.h"

namespace sfsat {

struct SubjectBuildRun {
  std::string subject;  // the folder with turntable/ and calib_<joint>/
  std::string output;   // the model folder
  SubjectModelOptions options;
  std::vector<std::string> extra_inputs;  // e.g. the --config file: never written over
  int threads = 2;                        // reading
  bool binary_ply = true;
  bool quiet = false;
  bool force = false;
  std::string generator = "sfsat model build";  // provenance
};

// Every sequence the build reads exists, or an error naming each missing one.
Status CheckSubjectDir(const std::string& subject, const SubjectModelOptions& options);

// Every num_threads key of the stages, as option keys.
nlohmann::json SubjectModelThreadKeys(int threads);

StatusOr<SubjectModel> RunSubjectBuild(const SubjectBuildRun& run);

}  // namespace sfsat
