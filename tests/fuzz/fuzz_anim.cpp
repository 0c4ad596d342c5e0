// libFuzzer target: the animation loaders (engine/anim/mesh_animation.cpp,
// engine/anim/gltf_animation.cpp). Input that starts with "glTF" or '{' goes to the glTF
// animation baker (.glb or .gltf); anything else is an OBJ sequence: the bytes are split at
// lines "#frame" into frames 0.obj, 1.obj, ... of a folder, which loadObjSequence reads.
#include <cstring>

#include "anim/gltf_animation.h"
#include "anim/mesh_animation.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fs = std::filesystem;
  if (size >= 4 && std::memcmp(data, "glTF", 4) == 0) {
    const std::string path = strata::fuzz::writeScratch("anim.glb", data, size);
    strata::fuzz::expectLoadOrRefusal([&] { strata::anim::loadGltfAnimation(path); });
    return 0;
  }
  if (size >= 1 && data[0] == '{') {
    const std::string path = strata::fuzz::writeScratch("anim.gltf", data, size);
    strata::fuzz::expectLoadOrRefusal([&] { strata::anim::loadGltfAnimation(path); });
    return 0;
  }
  const fs::path dir = strata::fuzz::scratchDir() / "seq";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string text(reinterpret_cast<const char*>(data), size);
  size_t start = 0;
  for (int frame = 0; frame < 16 && start <= text.size(); ++frame) {
    size_t cut = text.find("#frame\n", start);
    const std::string part = text.substr(start, cut == std::string::npos ? std::string::npos : cut - start);
    std::ofstream(dir / (std::to_string(frame) + ".obj"), std::ios::binary) << part;
    if (cut == std::string::npos) break;
    start = cut + 7;
  }
  strata::fuzz::expectLoadOrRefusal([&] { strata::anim::loadObjSequence(dir.string()); });
  return 0;
}
