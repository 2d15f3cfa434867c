#include "apps/pipeline/subject.h"

#include "renderer/avatar/gltf_io.h"
#include "renderer/avatar/procedural_avatar.h"

namespace sfsat {

StatusOr<Avatar> BuildAvatar(const AvatarSpec& spec) {
  if (spec.source == "builtin:default" || spec.source == "builtin:plain") {
    ProceduralAvatarParams params;
    params.plain = spec.source == "builtin:plain";
    for (const auto& [key, value] : spec.params) {
      SFSAT_RETURN_IF_ERROR(SetProceduralParam(&params, key, value).WithContext("avatar params"));
    }
    return MakeProceduralAvatar(params);
  }
  if (spec.source.rfind("builtin:", 0) == 0) {
    return Status::Error("avatar source '" + spec.source +
                         "': unknown builtin (expected builtin:default or builtin:plain)");
  }
  RoleMap roles;
  if (!spec.role_map.empty()) {
    SFSAT_ASSIGN_OR_RETURN(roles, ReadRoleMap(spec.role_map));
  }
  return LoadGltfAvatar(spec.source, spec.role_map.empty() ? nullptr : &roles);
}

}  // namespace sfsat
