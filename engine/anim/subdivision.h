// Midpoint subdivision of a whole mesh animation (every pose refined the same way), used to
// make larger test cases from real data (thesis Table 3.1's 42K-vertex elephant size).
#pragma once

#include "anim/mesh_animation.h"

namespace strata::anim {

/// One 1:4 midpoint subdivision of every face.
MeshAnimation subdivideMidpoint(const MeshAnimation& anim);

/// Full midpoint levels while they stay at or under `targetVertices`, then splits the
/// longest remaining edges (rest-pose length; red-green refinement: faces with one, two or
/// three split edges become two, three or four triangles) until the vertex count reaches
/// the target. Crack-free, orientation-preserving; a target below the current count
/// returns the animation unchanged.
MeshAnimation subdivideToVertexCount(const MeshAnimation& anim, int targetVertices);

}  // namespace strata::anim
