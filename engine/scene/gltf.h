// glTF 2.0 reader (.gltf and .glb, through tinygltf): the triangle meshes of the default
// scene (or of every root node when there is none), with node transforms applied, merged
// into one mesh. Accessors are checked (types, bounds, index ranges, finite values), node
// cycles are detected; every problem throws InputError naming the file.
#pragma once

#include <string>

#include "scene/mesh.h"

namespace strata {

Mesh loadGltf(const std::string& path);

}  // namespace strata
