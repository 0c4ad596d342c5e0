// libFuzzer target: the glTF 2.0 loader (engine/scene/gltf.cpp, tinygltf underneath). Input
// that starts with the GLB magic "glTF" is loaded as .glb, anything else as .gltf text.
#include <cstring>

#include "fuzz_common.h"
#include "scene/gltf.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const std::string path = strata::fuzz::writeScratch(glb ? "fuzz.glb" : "fuzz.gltf", data, size);
  strata::fuzz::expectLoadOrRefusal([&] { strata::loadGltf(path); });
  return 0;
}
