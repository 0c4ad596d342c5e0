#include "scene/mesh.h"

#include <cmath>

#include <glm/geometric.hpp>

#include "core/error.h"

namespace strata {

void validateMesh(const Mesh& mesh, const std::string& source) {
  if (mesh.positions.empty()) throw InputError(source, "mesh '" + mesh.name + "' has no vertices");
  if (mesh.indices.empty() || mesh.indices.size() % 3 != 0)
    throw InputError(source,
                     "mesh '" + mesh.name + "' has no triangles (or an index count that is not a multiple of 3)");
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const glm::vec3& p = mesh.positions[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw InputError(
          source, "mesh '" + mesh.name + "' vertex " + std::to_string(i) + " has a non-finite coordinate (NaN or Inf)");
  }
  for (std::size_t i = 0; i < mesh.indices.size(); ++i)
    if (mesh.indices[i] >= mesh.positions.size())
      throw InputError(source, "mesh '" + mesh.name + "' index " + std::to_string(i) + " = " +
                                   std::to_string(mesh.indices[i]) + " is out of range (" +
                                   std::to_string(mesh.positions.size()) + " vertices)");
  if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size())
    throw InputError(source, "mesh '" + mesh.name + "' has " + std::to_string(mesh.normals.size()) + " normals for " +
                                 std::to_string(mesh.positions.size()) + " vertices");
  for (std::size_t i = 0; i < mesh.normals.size(); ++i) {
    const glm::vec3& n = mesh.normals[i];
    if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z))
      throw InputError(source, "mesh '" + mesh.name + "' normal " + std::to_string(i) + " is not finite");
  }
}

void computeNormals(Mesh& mesh) {
  mesh.normals.assign(mesh.positions.size(), glm::vec3(0.0f));
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
    // The cross product's length is twice the area: area weighting for free.
    const glm::vec3 n = glm::cross(mesh.positions[b] - mesh.positions[a], mesh.positions[c] - mesh.positions[a]);
    mesh.normals[a] += n;
    mesh.normals[b] += n;
    mesh.normals[c] += n;
  }
  for (glm::vec3& n : mesh.normals) {
    const float len = glm::length(n);
    n = len > 0.0f ? n / len : glm::vec3(0.0f, 0.0f, 1.0f);
  }
}

}  // namespace strata
