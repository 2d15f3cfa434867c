// sfsat avatar [--param key=value ...] [--plain] -o out.glb: writes the procedural
// avatar (renderer/avatar/procedural_avatar.h) as a skinned glTF 2.0 binary that any
// glTF viewer opens, plus its effective parameters as YAML beside it
// (out.glb -> out.params.yaml). Prints one summary line on stdout. Each file is
// written whole, through a temporary file and a rename; -o naming a folder, and a
// failed or short write (a full disk), are errors.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "apps/command_registry.h"
#include "core/io/text_file.h"
#include "renderer/avatar/gltf_io.h"
#include "renderer/avatar/procedural_avatar.h"

namespace sfsat {
namespace {

struct AvatarCommandOptions {
  std::vector<std::string> params;  // "key=value"
  bool plain = false;
  std::string output;
};

std::string ParamHelp() {
  std::ostringstream os;
  os << "Procedural avatar parameters (--param key=value, repeatable):\n";
  for (const ProceduralParamInfo& info : ProceduralParamTable())
    os << "  " << std::left << std::setw(20) << info.key << " default " << std::setw(8)
       << info.value << " " << info.description << "\n";
  return os.str();
}

Status RunAvatar(const AvatarCommandOptions& o) {
  ProceduralAvatarParams params;
  for (const std::string& kv : o.params) {
    const size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      return Status::Error("--param '" + kv + "': expected key=value");
    const std::string key = kv.substr(0, eq), text = kv.substr(eq + 1);
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || end == nullptr || *end != '\0')
      return Status::Error("--param " + key + ": '" + text + "' is not a number");
    SFSAT_RETURN_IF_ERROR(SetProceduralParam(&params, key, value));
  }
  if (o.plain) params.plain = true;
  SFSAT_RETURN_IF_ERROR(params.Check());

  const auto t0 = std::chrono::steady_clock::now();
  SFSAT_ASSIGN_OR_RETURN(const Avatar avatar, MakeProceduralAvatar(params));
  const double build_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::filesystem::path out(o.output);
  if (out.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(out.parent_path(), ec);
    if (ec)
      return Status::Error(out.parent_path().string() + ": cannot create folder: " + ec.message());
  }
  SFSAT_RETURN_IF_ERROR(WriteAvatarGlb(o.output, avatar));

  std::filesystem::path yaml_path = out;
  yaml_path.replace_extension(".params.yaml");
  std::ostringstream yaml;
  yaml << "# sfsat avatar: effective procedural avatar parameters for " << out.filename().string()
       << "\n";
  yaml << std::setprecision(10);
  for (const ProceduralParamInfo& info : ProceduralParamTable(params)) {
    if (info.key == "arm_abduction_deg" || info.key == "leg_abduction_deg") continue;
    yaml << info.key << ": " << info.value << "\n";
  }
  SFSAT_RETURN_IF_ERROR(WriteTextFileAtomically(yaml_path.string(), yaml.str()));

  float z_min = 1e30f, z_max = -1e30f;
  for (const auto& p : avatar.mesh.positions) {
    z_min = std::min(z_min, p.z());
    z_max = std::max(z_max, p.z());
  }
  std::printf("%s: %d vertices, %d triangles, %d joints, height %.3f m%s (built in %.2f s)\n",
              o.output.c_str(), avatar.mesh.num_vertices(), avatar.mesh.num_triangles(),
              avatar.skeleton.num_joints(), z_max - z_min, params.plain ? ", plain" : "", build_s);
  return Status::Ok();
}

void SetUp(CLI::App& cmd, CommandAction* action) {
  auto opts = std::make_shared<AvatarCommandOptions>();
  cmd.add_option("--param", opts->params, "Avatar parameter key=value (repeatable); see below")
      ->type_name("KEY=VALUE");
  cmd.add_flag("--plain", opts->plain, "Uniform colors per garment (no patterns)");
  cmd.add_option("-o,--output", opts->output, "Output .glb file")->required();
  cmd.footer(ParamHelp());
  *action = [opts]() -> Status { return RunAvatar(*opts); };
}

}  // namespace
}  // namespace sfsat

SFSAT_REGISTER_COMMAND(avatar, "Write the procedural avatar as a skinned glTF 2.0 binary (.glb)",
                       sfsat::SetUp);
