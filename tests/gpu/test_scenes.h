// Scene helpers shared by the GPU and image tests.
#pragma once

#include <algorithm>
#include <numeric>
#include <random>

#include "scene/scene.h"

namespace strata::testing {

/// Shuffles the triangles of every mesh (same geometry, other primitive order): on lavapipe
/// arrival order is submission order, so this proves a method really sorts (LAVAPIPE.md).
inline Scene shuffledTriangles(Scene s, uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (Mesh& m : s.meshes) {
    std::vector<uint32_t> tri(m.triangleCount());
    std::iota(tri.begin(), tri.end(), 0u);
    std::shuffle(tri.begin(), tri.end(), rng);
    std::vector<uint32_t> idx;
    for (uint32_t t : tri) idx.insert(idx.end(), {m.indices[3 * t], m.indices[3 * t + 1], m.indices[3 * t + 2]});
    m.indices = idx;
  }
  return s;
}

}  // namespace strata::testing
