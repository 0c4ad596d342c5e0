// Procedural meshes with known geometry, for tests and built-in scenes.
#pragma once

#include <cstdint>

#include <glm/vec3.hpp>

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
/// The axis-aligned box [lo, hi] with every face split into square cells of side `cell`
/// (lo, hi multiples of it), two triangles per cell, vertices from the lattice k * cell.
/// Boxes on one lattice that share a face plane produce bit-identical triangles where
/// their faces overlap (same vertices, same order): exact coplanarity.
Mesh makeLatticeBox(const glm::vec3& lo, const glm::vec3& hi, float cell);

/// The same surface specified differently, for copies that are coplanar only
/// mathematically: every triangle's corners rotated by `r` (a,b,c -> b,c,a for r = 1;
/// winding kept).
Mesh withRotatedCorners(const Mesh& m, uint32_t r);
/// Every triangle split into four at its edge midpoints (the new vertices lie on the
/// triangle's plane up to rounding; shared edges stay watertight).
Mesh withMidpointSplit(const Mesh& m);

}  // namespace strata
