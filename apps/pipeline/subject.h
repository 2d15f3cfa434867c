// Building what a scenario describes: its avatar, rig and motion.
#pragma once

#include <string>
#include <vector>

#include "core/camera/rig.h"
#include "core/util/status.h"
#include "renderer/avatar/avatar.h"
#include "scenarios/scenario/scenario.h"

namespace sfsat {

// "builtin:default", "builtin:plain" (with params) or a glTF path with its role map.
StatusOr<Avatar> BuildAvatar(const AvatarSpec& spec);

}  // namespace sfsat
