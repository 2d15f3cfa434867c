// CLI11 flags shared by several commands, and the flags that fill the option
// sources of apps/pipeline/option_sources.h. Each shorthand flag's help names the
// keys it sets.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "apps/pipeline/hull_run_options.h"
#include "apps/pipeline/option_sources.h"
#include "apps/pipeline/render_scenario.h"

namespace sfsat {

// --config FILE and --set KEY=VALUE (repeatable); example is a setting for the help.
void AddOptionSourceFlags(CLI::App& cmd, OptionSources* sources, const std::string& example);

// --options-table: prints table() (a Markdown table of the option keys) and exits.
void AddOptionsTableFlag(CLI::App& cmd, std::function<std::string()> table);

// Upper bound of a --threads flag (which takes 1 to this many workers).
inline constexpr int kMaxThreadsFlag = 1024;

// --conservative, --outside-unconstrained, --no-csps, --threads.
void AddHullShorthandFlags(CLI::App& cmd, HullShorthandFlags* flags);

// --force: replace a non-empty output folder that is not an earlier output of
// the command (core/io/output_folder.h).
void AddForceFlag(CLI::App& cmd, bool* force);

// --frames, --cameras, --size, --backend, --noise, --seed, --sheet-frame,
// --posed-mesh-every, --msaa, --quiet, --force.
void AddRenderOverrideOptions(CLI::App& cmd, RenderOverrides* overrides);

}  // namespace sfsat
