// Subcommands of `sfsat eval` ("sfsat eval hull", later "sfsat eval track"):
// a second-level registry like apps/command_registry.h, so each evaluation can
// live in its own apps/commands/eval_<name>_command.cc without editing the
// eval command:
//
//   namespace {
//   void SetUp(CLI::App& cmd, sfsat::CommandAction* action) { ... as for a command ... }
//   }  // namespace
//   SFSAT_REGISTER_EVAL_SUBCOMMAND(track, "Score a tracked motion against gt/", SetUp);
//
// apps/commands/eval_command.cc turns every registration into a CLI11
// subcommand of `eval` and runs the one that was parsed.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "apps/command_registry.h"

namespace sfsat {

std::vector<CommandRegistration>& EvalSubcommandRegistry();  // in eval_command.cc

struct EvalSubcommandRegistrar {
  EvalSubcommandRegistrar(std::string name, std::string description, CommandSetUp set_up) {
    EvalSubcommandRegistry().push_back(
        {std::move(name), std::move(description), std::move(set_up)});
  }
};

}  // namespace sfsat

#define SFSAT_REGISTER_EVAL_SUBCOMMAND(name, description, set_up)                 \
  static ::sfsat::EvalSubcommandRegistrar sfsat_eval_subcommand_registrar_##name( \
      #name, description, set_up)
