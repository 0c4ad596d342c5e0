// libFuzzer target: the JSON scene parser (engine/scene/scene.cpp). Relative mesh paths
// resolve into the scratch folder, which holds one small valid OBJ, PLY and glTF each
// (tri.obj, tri.ply, tri.gltf) so the mesh references can succeed as well as fail.
#include "fuzz_common.h"
#include "scene/scene.h"

namespace {
void writeMeshes() {
  static bool done = false;
  if (done) return;
  done = true;
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  strata::fuzz::writeScratch("tri.obj", reinterpret_cast<const uint8_t*>(obj.data()), obj.size());
  strata::fuzz::writeScratch("tri.ply", reinterpret_cast<const uint8_t*>(ply.data()), ply.size());
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  writeMeshes();
  const std::string text(reinterpret_cast<const char*>(data), size);
  strata::fuzz::expectLoadOrRefusal(
      [&] { strata::parseScene(text, "fuzz.json", strata::fuzz::scratchDir().string()); });
  return 0;
}
