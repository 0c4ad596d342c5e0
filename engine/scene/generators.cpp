#include "scene/generators.h"

#include <cmath>
#include <random>

#include <glm/geometric.hpp>

namespace strata {
namespace {
constexpr float kPi = 3.14159265358979323846f;
}

Mesh makeQuad() {
  Mesh m;
  m.name = "quad";
  m.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  m.normals.assign(4, {0, 0, 1});
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

Mesh makeCube() {
  Mesh m;
  m.name = "cube";
  // One face per (axis, sign): 4 vertices each so the normals are flat.
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      glm::vec3 n(0.0f);
      n[axis] = static_cast<float>(sign);
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const uint32_t base = static_cast<uint32_t>(m.positions.size());
      const float corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
      for (const auto& c : corners) {
        glm::vec3 p = n;
        p[u] = c[0];
        p[v] = c[1];
        m.positions.push_back(p);
        m.normals.push_back(n);
      }
      // Counter-clockwise seen from outside.
      if (sign > 0)
        m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
      else
        m.indices.insert(m.indices.end(), {base, base + 2, base + 1, base, base + 3, base + 2});
    }
  }
  return m;
}

Mesh makeSphere(uint32_t slices, uint32_t stacks) {
  Mesh m;
  m.name = "sphere";
  for (uint32_t i = 0; i <= stacks; ++i) {
    const float phi = kPi * static_cast<float>(i) / static_cast<float>(stacks);
    for (uint32_t j = 0; j <= slices; ++j) {
      const float theta = 2.0f * kPi * static_cast<float>(j) / static_cast<float>(slices);
      glm::vec3 p(std::sin(phi) * std::cos(theta), std::cos(phi), std::sin(phi) * std::sin(theta));
      m.positions.push_back(p);
      m.normals.push_back(p);
    }
  }
  const uint32_t row = slices + 1;
  for (uint32_t i = 0; i < stacks; ++i)
    for (uint32_t j = 0; j < slices; ++j) {
      const uint32_t a = i * row + j, b = a + row;
      if (i != 0) m.indices.insert(m.indices.end(), {a, a + 1, b});
      if (i + 1 != stacks) m.indices.insert(m.indices.end(), {a + 1, b + 1, b});
    }
  return m;
}

Mesh makeTorus(float R, float r, uint32_t majorSegments, uint32_t minorSegments) {
  Mesh m;
  m.name = "torus";
  for (uint32_t i = 0; i <= majorSegments; ++i) {
    const float u = 2.0f * kPi * static_cast<float>(i) / static_cast<float>(majorSegments);
    const glm::vec3 centre(R * std::cos(u), 0.0f, R * std::sin(u));
    for (uint32_t j = 0; j <= minorSegments; ++j) {
      const float v = 2.0f * kPi * static_cast<float>(j) / static_cast<float>(minorSegments);
      const glm::vec3 n(std::cos(v) * std::cos(u), std::sin(v), std::cos(v) * std::sin(u));
      m.positions.push_back(centre + r * n);
      m.normals.push_back(n);
    }
  }
  const uint32_t row = minorSegments + 1;
  for (uint32_t i = 0; i < majorSegments; ++i)
    for (uint32_t j = 0; j < minorSegments; ++j) {
      const uint32_t a = i * row + j, b = a + row;
      m.indices.insert(m.indices.end(), {a, a + 1, b, a + 1, b + 1, b});
    }
  return m;
}

Mesh makeParallelQuads(uint32_t n, float spacing) {
  Mesh m;
  m.name = "parallel_quads";
  for (uint32_t i = 0; i < n; ++i) {
    const float z = -static_cast<float>(i) * spacing;
    const uint32_t base = static_cast<uint32_t>(m.positions.size());
    for (glm::vec3 p : {glm::vec3(-1, -1, z), glm::vec3(1, -1, z), glm::vec3(1, 1, z), glm::vec3(-1, 1, z)}) {
      m.positions.push_back(p);
      m.normals.push_back({0, 0, 1});
    }
    m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  }
  return m;
}

Mesh makeTriangleSoup(uint32_t count, float size, uint64_t seed) {
  Mesh m;
  m.name = "triangle_soup";
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> centre(-1.0f, 1.0f), offset(-0.5f, 0.5f);
  for (uint32_t t = 0; t < count; ++t) {
    const glm::vec3 c(centre(rng), centre(rng), centre(rng));
    const uint32_t base = static_cast<uint32_t>(m.positions.size());
    for (int k = 0; k < 3; ++k) m.positions.push_back(c + size * glm::vec3(offset(rng), offset(rng), offset(rng)));
    m.indices.insert(m.indices.end(), {base, base + 1, base + 2});
  }
  computeNormals(m);
  return m;
}

}  // namespace strata
