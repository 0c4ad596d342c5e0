// One reader of glTF 2.0 accessors for the scene loader (scene/gltf.cpp) and the animation
// loader (anim/gltf_animation.cpp). Implemented in scene/gltf.cpp, the translation unit
// that compiles tinygltf.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace tinygltf {
class Model;
}

namespace strata {

struct GltfAccessor {
  std::vector<double> values;  // count x components
  std::size_t count = 0;
  int components = 0;     // 1 (SCALAR) .. 16 (MAT4)
  int componentType = 0;  // TINYGLTF_COMPONENT_TYPE_*
  double at(std::size_t i, int c) const { return values[i * static_cast<std::size_t>(components) + c]; }
};

/// Accessor `index` of `m` as doubles: bounds of accessor, view and buffer checked,
/// normalised integers mapped to [0, 1] / [-1, 1] as the spec says, sparse substitutions
/// applied; no bufferView means zeros. Every problem throws InputError(src, what + ": ..."). Values are not checked
/// for being finite (the callers name what is wrong in their terms).
GltfAccessor readGltfAccessor(const tinygltf::Model& m, int index, const std::string& src, const std::string& what);

/// The checks both glTF loaders make before tinygltf reads the file: the JSON (or the GLB's
/// JSON chunk) parses, the common properties have their schema types (no negative offset or
/// index, no string for a number), and no required or compression extension is used that
/// the loaders cannot read (KHR_draco_mesh_compression is named, not misreported).
void checkGltfSchemaOfFile(const std::string& path, bool binary);

}  // namespace strata
