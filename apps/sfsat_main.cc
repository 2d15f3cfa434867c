// sfsat: the command-line front end. Subcommands register themselves
// (apps/command_registry.h); this file only parses and dispatches.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <iostream>
#include <new>
#include <string>

#include "apps/command_registry.h"
#include "core/util/malloc_config.h"

namespace sfsat {
std::vector<CommandRegistration>& CommandRegistry() {
  static std::vector<CommandRegistration> registry;
  return registry;
}

namespace {

// Runs one command's action. An exception that escapes it (a library throwing
// where no reader expected it) becomes an error status, so that every failure
// reaches the user as one line and exit code 1 instead of an abort.
Status RunGuarded(const CommandAction& action) {
  try {
    return action();
  } catch (const std::bad_alloc&) {
    return Status::Error("out of memory");
  } catch (const std::exception& e) {
    return Status::Error(e.what());
  } catch (...) {
    return Status::Error("unknown exception");
  }
}

}  // namespace
}  // namespace sfsat

int main(int argc, char** argv) {
  sfsat::ConfigureMalloc();  // first: the allocator settings of every sfsat binary

  CLI::App app{
      "sfsat: synthetic benchmark and evaluation harness for markerless human modeling and "
      "motion capture (Shape-From-Silhouette Across Time)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "sfsat 0.1.0");

  auto& registry = sfsat::CommandRegistry();
  std::sort(registry.begin(), registry.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  std::vector<std::pair<CLI::App*, sfsat::CommandAction>> commands;
  commands.reserve(registry.size());
  for (const auto& reg : registry) {
    CLI::App* sub = app.add_subcommand(reg.name, reg.description);
    commands.emplace_back(sub, sfsat::CommandAction());
    reg.set_up(*sub, &commands.back().second);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);  // prints help or the usage error; 0 for --help
  } catch (const std::exception& e) {
    std::cerr << "sfsat: error: " << e.what() << "\n";
    return 1;
  }

  for (auto& [sub, action] : commands) {
    if (!sub->parsed()) continue;
    if (!action) {
      std::cerr << "sfsat " << sub->get_name() << ": nothing to run (see --help)\n";
      return 2;
    }
    const sfsat::Status status = sfsat::RunGuarded(action);
    if (!status.ok()) {
      std::cerr << "sfsat " << sub->get_name() << ": error: " << status.message() << "\n";
      return 1;
    }
    return 0;
  }
  return 2;
}
