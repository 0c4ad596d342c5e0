// strata-anim info --anim DIR|FILE: loads an OBJ sequence or a glTF animation and prints its sizes.
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "anim/gltf_animation.h"
#include "command.h"
#include "core/error.h"

namespace {
std::function<int()> defineInfo(CLI::App& cmd) {
  auto dir = std::make_shared<std::string>();
  cmd.add_option("--anim", *dir, "OBJ sequence folder (rest pose DIR.obj beside it) or a .gltf/.glb file")
      ->type_name("DIR|FILE");
  return [dir] {
    if (dir->empty()) throw strata::UsageError("strata-anim info", "--anim DIR is required");
    const auto a = strata::anim::loadAnimation(*dir);  // an OBJ folder or a glTF file
    std::printf("%s: %d vertices, %d faces, %d poses\n", a.name.c_str(), a.vertexCount(), a.faceCount(), a.poseCount());
    return 0;
  };
}
const strata::tools::RegisterAnimCommand reg("info",
                                             {"print the sizes of an OBJ sequence or a glTF animation", defineInfo});
}  // namespace
