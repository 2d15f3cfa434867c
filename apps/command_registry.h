// How sfsat subcommands plug into the one CLI binary.
//
// Each command lives in its own apps/commands/<name>_command.cc and registers
// itself at static-initialisation time:
//
//   namespace {
//   void SetUp(CLI::App& cmd, sfsat::CommandAction* action) {
//     auto opts = std::make_shared<MyOptions>();
//     cmd.add_option("-o,--output", opts->output, "Output directory")->required();
//     *action = [opts]() -> sfsat::Status { return RunMine(*opts); };
//   }
//   }  // namespace
//   SFSAT_REGISTER_COMMAND(avatar, "Write the procedural avatar as .glb", SetUp);
//
// main() builds a CLI11 subcommand per registered command, parses, runs the
// chosen action and turns its Status into the exit code (0 ok, 1 error, 2 usage)
// and a one-line "sfsat <command>: error: ..." message on stderr.
// Nested commands ("sfsat eval hull") add CLI11 subcommands to `cmd` in SetUp and
// set the action according to which one was parsed.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "core/util/status.h"

namespace sfsat {

using CommandAction = std::function<Status()>;
using CommandSetUp = std::function<void(CLI::App& command, CommandAction* action)>;

struct CommandRegistration {
  std::string name;
  std::string description;
  CommandSetUp set_up;
};

std::vector<CommandRegistration>& CommandRegistry();

struct CommandRegistrar {
  CommandRegistrar(std::string name, std::string description, CommandSetUp set_up) {
    CommandRegistry().push_back({std::move(name), std::move(description), std::move(set_up)});
  }
};

}  // namespace sfsat

#define SFSAT_REGISTER_COMMAND(name, description, set_up) \
  static ::sfsat::CommandRegistrar sfsat_command_registrar_##name(#name, description, set_up)
