// `sfsat model build`: set up by model_command.cc as a subcommand of `model`.
#pragma once

#include <CLI/CLI.hpp>

#include "apps/command_registry.h"

namespace sfsat {

void SetUpModelBuild(CLI::App& cmd, CommandAction* action);

}  // namespace sfsat
