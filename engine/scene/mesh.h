// A triangle mesh as the loaders and generators produce it: positions, optional normals,
// and an index list of triangles. Plain data, no GPU state.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace strata {

struct Mesh {
  std::string name;
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  // empty, or one per position
  std::vector<uint32_t> indices;   // 3 per triangle

  std::size_t triangleCount() const { return indices.size() / 3; }
};

/// Throws InputError(source, ...) if the mesh breaks an invariant: no triangles, an index
/// out of range, a non-finite coordinate, normals not one per vertex.
void validateMesh(const Mesh& mesh, const std::string& source);

/// Recomputes smooth per-vertex normals (area-weighted face normals).
void computeNormals(Mesh& mesh);

}  // namespace strata
