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

namespace {
// The two triangles of the quad of vertices base..base+3 (corners counter-clockwise in the
// face's (u, v) frame, u x v = the axis): counter-clockwise seen from outside for either sign.
void appendQuadIndices(Mesh& m, uint32_t base, int sign) {
  if (sign > 0)
    m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  else
    m.indices.insert(m.indices.end(), {base, base + 2, base + 1, base, base + 3, base + 2});
}
}  // namespace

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
      appendQuadIndices(m, base, sign);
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

Mesh makeLatticeBox(const glm::vec3& lo, const glm::vec3& hi, float cell) {
  Mesh m;
  m.name = "lattice_box";
  // Integer lattice coordinates, so every box on the lattice computes a shared corner with
  // the same float operations.
  int klo[3], khi[3];
  for (int a = 0; a < 3; ++a) {
    klo[a] = static_cast<int>(std::lround(lo[a] / cell));
    khi[a] = static_cast<int>(std::lround(hi[a] / cell));
  }
  auto at = [cell](int x, int y, int z) {
    return glm::vec3(static_cast<float>(x) * cell, static_cast<float>(y) * cell, static_cast<float>(z) * cell);
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int sign = -1; sign <= 1; sign += 2) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      glm::vec3 n(0.0f);
      n[axis] = static_cast<float>(sign);
      const int k = sign > 0 ? khi[axis] : klo[axis];
      for (int i = klo[u]; i < khi[u]; ++i)
        for (int j = klo[v]; j < khi[v]; ++j) {
          int c[4][3];
          const int cu[4] = {i, i + 1, i + 1, i}, cv[4] = {j, j, j + 1, j + 1};
          const uint32_t base = static_cast<uint32_t>(m.positions.size());
          for (int q = 0; q < 4; ++q) {
            c[q][axis] = k;
            c[q][u] = cu[q];
            c[q][v] = cv[q];
            m.positions.push_back(at(c[q][0], c[q][1], c[q][2]));
            m.normals.push_back(n);
          }
          appendQuadIndices(m, base, sign);
        }
    }
  return m;
}

Mesh withRotatedCorners(const Mesh& src, uint32_t r) {
  Mesh m = src;
  r %= 3;
  for (size_t t = 0; t + 2 < m.indices.size(); t += 3)
    for (uint32_t k = 0; k < 3; ++k) m.indices[t + k] = src.indices[t + (k + r) % 3];
  return m;
}

Mesh withMidpointSplit(const Mesh& src) {
  Mesh m;
  m.name = src.name;
  m.positions = src.positions;
  m.normals = src.normals;
  const bool normals = src.normals.size() == src.positions.size();
  auto mid = [&](uint32_t a, uint32_t b) {
    // (a + b) * 0.5 is symmetric in a and b: both triangles of an edge get the same vertex.
    m.positions.push_back((src.positions[a] + src.positions[b]) * 0.5f);
    if (normals) {
      const glm::vec3 n = src.normals[a] + src.normals[b];
      m.normals.push_back(glm::length(n) > 0.0f ? glm::normalize(n) : src.normals[a]);
    }
    return static_cast<uint32_t>(m.positions.size() - 1);
  };
  for (size_t t = 0; t + 2 < src.indices.size(); t += 3) {
    const uint32_t a = src.indices[t], b = src.indices[t + 1], c = src.indices[t + 2];
    const uint32_t ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
    m.indices.insert(m.indices.end(), {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca});
  }
  return m;
}

}  // namespace strata
