// Procedural meshes with known geometry, for tests and built-in scenes.
#pragma once

#include <cstdint>
#include <functional>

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

namespace strata {

/// A closed surface of sphere topology: the unit sphere's rings (`rings` - 1 of them, plus
/// one vertex per pole, `segments` vertices per ring, the seam shared, so the mesh is
/// watertight) moved by `deform`; counter-clockwise seen from outside the unit sphere,
/// smooth normals recomputed.
Mesh makeDeformedSphere(uint32_t segments, uint32_t rings, const std::function<glm::vec3(const glm::vec3&)>& deform);
/// A sphere whose top is pushed down through its own bottom (thesis Figs. 8.3, 8.5 in 3D):
/// points of the upper hemisphere within `radius` of the y axis move down by up to `depth`,
/// so the pushed cap crosses the bottom along one loop; the region between the sheets
/// inside the loop has w = -1 (positive and alternating border: a genus-1 solid; parity:
/// a ball with a plug through it).
Mesh makePushedSphere(uint32_t segments, uint32_t rings, float depth = 2.6f, float radius = 0.6f);
/// A closed torus-topology surface from a periodic uniform cubic B-spline control net (a
/// NURBS-like surface with unit weights), evaluated at (8 x 2^level) x (6 x 2^level)
/// samples, the seams shared: one section of its tube is pushed across the hole, so it
/// crosses the opposite section (self-crossing). level in 0..6.
Mesh makeBSplineTorus(uint32_t level);

}  // namespace strata
