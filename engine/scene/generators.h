// Procedural meshes with known geometry, for tests and built-in scenes.
#pragma once

#include <cstdint>

#include "scene/mesh.h"

namespace strata {

Mesh makeQuad();                                    // [-1,1]^2 at z = 0, facing +z
Mesh makeCube();                                    // [-1,1]^3, 24 vertices, flat faces
Mesh makeSphere(uint32_t slices, uint32_t stacks);  // unit radius
Mesh makeTorus(float majorRadius, float minorRadius, uint32_t majorSegments, uint32_t minorSegments);
/// n quads [-1,1]^2 stacked along z at z = -i * spacing (i = 0..n-1): n layers per pixel.
Mesh makeParallelQuads(uint32_t n, float spacing);
/// `count` random triangles in [-1,1]^3 with edge lengths up to `size`, from a seed.
Mesh makeTriangleSoup(uint32_t count, float size, uint64_t seed);

}  // namespace strata
