#include "apps/command_flags.h"

#include <iostream>

namespace sfsat {

void AddOptionSourceFlags(CLI::App& cmd, OptionSources* sources, const std::string& example) {
  cmd.add_option("--config", sources->config_file,
                 "Options file, JSON or YAML, of the keys of --options-table");
  cmd.add_option("--set", sources->settings,
                 "Option KEY=VALUE, e.g. " + example +
                     " (repeatable; after --config and the "
                     "shorthand flags)");
}

void AddOptionsTableFlag(CLI::App& cmd, std::function<std::string()> table) {
  cmd.add_flag_callback(
      "--options-table",
      [table] {
        std::cout << table();
        throw CLI::Success();
      },
      "Print every option key with its default, unit and meaning (Markdown) and exit");
}

void AddHullShorthandFlags(CLI::App& cmd, HullShorthandFlags* f) {
  cmd.add_flag("--conservative", f->conservative,
               "Conservative carving, which contains the shape (= --set "
               "sfs.hull.carving=conservative)");
  cmd.add_flag("--outside-unconstrained", f->outside_unconstrained,
               "Points projecting outside an image, beyond a side its silhouette reaches, are "
               "not constrained by it (= --set sfs.hull.outside_image=unconstrained and "
               "sfs.edges.outside_image=unconstrained)");
  cmd.add_flag("--no-csps", f->no_csps, "Skip colored surface points (= --set compute_csps=false)");
  cmd.add_option("--threads", f->threads, "SFS threads (= --set sfs.<stage>.num_threads=N)")
      ->check(CLI::Range(1, kMaxThreadsFlag));
}

void AddForceFlag(CLI::App& cmd, bool* force) {
  cmd.add_flag("--force", *force,
               "Replace a non-empty output folder that is not an earlier output of this command");
}

void AddRenderOverrideOptions(CLI::App& cmd, RenderOverrides* o) {
  cmd.add_option("--frames", o->frames, "Render only the first N frames");
  cmd.add_option("--cameras", o->cameras, "Use N cameras on the scenario's ring");
  cmd.add_option("--size", o->size, "Image size WIDTHxHEIGHT (the field of view is kept)");
  cmd.add_option("--backend", o->backend, "GL backend: osmesa or egl")
      ->capture_default_str()
      ->check(CLI::IsMember({"osmesa", "egl"}));
  cmd.add_option("--noise", o->noise, "Noise profile: clean, realistic or harsh");
  cmd.add_option("--seed", o->seed, "Seed of sensor noise and calibration error");
  cmd.add_option("--sheet-frame", o->contact_sheet_frame,
                 "Frame shown in contact_sheet.png (-1 = middle, -2 = none)")
      ->capture_default_str();
  cmd.add_option("--posed-mesh-every", o->posed_mesh_every,
                 "Write gt/meshes/<frame>.ply every N frames (0 = none)")
      ->capture_default_str();
  cmd.add_option("--msaa", o->msaa, "Anti-aliasing samples of the color image (1 or 4)")
      ->capture_default_str()
      ->check(CLI::IsMember({1, 4}));
  cmd.add_flag("-q,--quiet", o->quiet, "No progress output");
  AddForceFlag(cmd, &o->force);
}

}  // namespace sfsat
