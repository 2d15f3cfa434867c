#include "apps/pipeline/true_pose_collisions.h"

#include <numeric>

#include "core/model/articulated_model_io.h"
#include "core/sequence/sequence.h"
#include "metrics/track/true_state.h"
#include "tracker/align/kinematic_chain.h"
#include "tracker/track/part_collisions.h"

namespace sfsat {

StatusOr<TruePoseCollisions> FindTruePoseCollisions(const std::string& model_dir,
                                                    const std::string& sequence_dir, int first,
                                                    int last, const TrackerOptions& options) {
  SFSAT_ASSIGN_OR_RETURN(const ArticulatedModel model, ReadArticulatedModel(model_dir));
  SFSAT_ASSIGN_OR_RETURN(const SequenceReader sequence, SequenceReader::Open(sequence_dir));
  const int num_frames = sequence.info().num_frames;
  if (last < 0) last = num_frames - 1;
  if (first < 0 || first > last || last >= num_frames) {
    return Status::Error(sequence_dir + ": frames " + std::to_string(first) + ":" +
                         std::to_string(last) + " are not within its " +
                         std::to_string(num_frames) + " frames");
  }
  std::vector<int> frames(last - first + 1);
  std::iota(frames.begin(), frames.end(), first);
  SFSAT_ASSIGN_OR_RETURN(const auto states, TrueModelStates(model, sequence_dir, frames, ""));
  SFSAT_ASSIGN_OR_RETURN(const KinematicChain chain, KinematicChain::FromModel(model));
  SFSAT_ASSIGN_OR_RETURN(const PartCollisionChecker checker,
                         PartCollisionChecker::Build(model, chain, options.remedy.collisions));
  TruePoseCollisions result;
  result.num_frames = static_cast<int>(frames.size());
  for (size_t k = 0; k < frames.size(); ++k) {
    const std::vector<PartCollision> found =
        checker.FindCollisions(PartTransformsRigid3d(chain, states[k]));
    if (found.empty()) continue;
    TruePoseCollisionFrame flagged{frames[k], {}};
    for (const PartCollision& c : found)
      flagged.collisions.push_back(CollisionName(model, chain, c));
    result.flagged.push_back(std::move(flagged));
  }
  return result;
}

}  // namespace sfsat
