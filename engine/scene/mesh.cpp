#include "scene/mesh.h"

#include <cmath>
#include <vector>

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
  // In double: the cross product of two edges of 1e20 overflows a float (a valid mesh far
  // from the origin or scaled up would otherwise get non-finite normals).
  std::vector<glm::dvec3> acc(mesh.positions.size(), glm::dvec3(0.0));
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
    if (a >= acc.size() || b >= acc.size() || c >= acc.size()) continue;  // validateMesh reports it
    const glm::dvec3 pa(mesh.positions[a]), pb(mesh.positions[b]), pc(mesh.positions[c]);
    // The cross product's length is twice the area: area weighting for free.
    const glm::dvec3 n = glm::cross(pb - pa, pc - pa);
    acc[a] += n;
    acc[b] += n;
    acc[c] += n;
  }
  mesh.normals.resize(acc.size());
  for (std::size_t i = 0; i < acc.size(); ++i) {
    const double len = glm::length(acc[i]);
    mesh.normals[i] = len > 0.0 && std::isfinite(len) ? glm::vec3(acc[i] / len) : glm::vec3(0.0f, 0.0f, 1.0f);
  }
}

}  // namespace strata
