// glTF 2.0 reader (.gltf and .glb, through tinygltf): the triangle meshes of the default
// scene (or of every root node when there is none), with node transforms applied, merged
// into one mesh. Accessors are checked (types, bounds, index ranges, finite values), node
// cycles are detected; every problem throws InputError naming the file.
#pragma once

#include <string>

#include "scene/mesh.h"

namespace strata {

/// The materials of the primitives loadGltf merged, reduced to what a scene object takes
/// (issue 13): alphaMode BLEND anywhere makes the mesh transparent with the smallest
/// baseColorFactor alpha of its BLEND primitives; MASK and OPAQUE are opaque (strata reads
/// no textures, so a MASK primitive is either kept whole, factor alpha >= alphaCutoff, or
/// cut whole: `masked` counts the primitives cut).
struct GltfMaterialSummary {
  enum class Mode { Opaque, Mask, Blend };
  Mode mode = Mode::Opaque;  // the most transparent mode among the primitives
  float blendAlpha = 1.0f;   // Blend: the smallest factor alpha of the BLEND primitives
  uint32_t masked = 0;       // MASK primitives whose factor alpha is below their cutoff
};

Mesh loadGltf(const std::string& path, GltfMaterialSummary* materials = nullptr);

}  // namespace strata
