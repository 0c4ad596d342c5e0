// strata-anim info --anim DIR|FILE: loads an OBJ sequence or a glTF animation and prints its sizes.
#include <cstdio>
#include <string>

#include "anim/gltf_animation.h"
#include "command.h"
#include "core/error.h"

namespace {
int runInfo(const std::vector<std::string>& args) {
  std::string dir;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--anim" && i + 1 < args.size())
      dir = args[++i];
    else
      throw strata::InputError("strata-anim info", "unknown or incomplete option '" + args[i] + "'");
  }
  if (dir.empty()) throw strata::InputError("strata-anim info", "--anim DIR is required");
  const auto a = strata::anim::loadAnimation(dir);  // an OBJ folder or a glTF file
  std::printf("%s: %d vertices, %d faces, %d poses\n", a.name.c_str(), a.vertexCount(), a.faceCount(), a.poseCount());
  return 0;
}
const strata::tools::RegisterAnimCommand reg("info", {"print the sizes of an OBJ sequence", runInfo, [] {
                                                        return std::string(
                                                            "usage: strata-anim info --anim DIR\n"
                                                            "  --anim DIR   OBJ sequence folder (rest pose DIR.obj "
                                                            "beside it): prints vertices, faces, poses\n");
                                                      }});
}  // namespace
