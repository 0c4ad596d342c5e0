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

namespace strata {

Mesh makeDeformedSphere(uint32_t segments, uint32_t rings, const std::function<glm::vec3(const glm::vec3&)>& deform) {
  Mesh m;
  m.name = "deformed_sphere";
  const double pi = 3.14159265358979323846;
  m.positions.push_back(deform({0.0f, 1.0f, 0.0f}));  // top pole
  for (uint32_t i = 1; i < rings; ++i) {
    const double phi = pi * double(i) / double(rings);
    for (uint32_t j = 0; j < segments; ++j) {
      const double theta = 2.0 * pi * double(j) / double(segments);
      m.positions.push_back(deform(
          glm::vec3(glm::dvec3(std::sin(phi) * std::cos(theta), std::cos(phi), std::sin(phi) * std::sin(theta)))));
    }
  }
  m.positions.push_back(deform({0.0f, -1.0f, 0.0f}));  // bottom pole
  const uint32_t bottom = static_cast<uint32_t>(m.positions.size() - 1);
  auto at = [&](uint32_t i, uint32_t j) { return 1 + (i - 1) * segments + j % segments; };
  // The winding of makeSphere: (a, a+1, b) and (a+1, b+1, b) with b one ring further down.
  for (uint32_t j = 0; j < segments; ++j) m.indices.insert(m.indices.end(), {0u, at(1, j + 1), at(1, j)});
  for (uint32_t i = 1; i + 1 < rings; ++i)
    for (uint32_t j = 0; j < segments; ++j) {
      const uint32_t a = at(i, j), a1 = at(i, j + 1), b = at(i + 1, j), b1 = at(i + 1, j + 1);
      m.indices.insert(m.indices.end(), {a, a1, b, a1, b1, b});
    }
  for (uint32_t j = 0; j < segments; ++j)
    m.indices.insert(m.indices.end(), {at(rings - 1, j), at(rings - 1, j + 1), bottom});
  computeNormals(m);
  return m;
}

Mesh makePushedSphere(uint32_t segments, uint32_t rings, float depth, float radius) {
  Mesh m = makeDeformedSphere(segments, rings, [depth, radius](const glm::vec3& p) {
    const float r = std::sqrt(p.x * p.x + p.z * p.z);
    const float s = r < radius ? (1.0f - (r / radius) * (r / radius)) : 0.0f;
    const float h = p.y > 0.0f ? p.y * p.y : 0.0f;
    return glm::vec3(p.x, p.y - depth * s * s * h, p.z);
  });
  m.name = "pushed_sphere";
  return m;
}

Mesh makeBSplineTorus(uint32_t level) {
  const uint32_t cu = 8, cv = 6;  // control points around the ring and around the tube
  const double pi = 3.14159265358979323846;
  std::vector<glm::dvec3> ctrl(cu * cv);
  for (uint32_t i = 0; i < cu; ++i) {
    const double u = 2.0 * pi * i / cu;
    // Section 0 of the tube is pulled across the hole, through the opposite section.
    const double R = i == 0 ? -0.55 : 1.0 + 0.15 * std::cos(2.0 * u);
    const double r = 0.45 + 0.12 * std::sin(3.0 * u);
    for (uint32_t j = 0; j < cv; ++j) {
      const double v = 2.0 * pi * j / cv;
      const double rr = r * (1.0 + 0.25 * std::cos(2.0 * v + u));
      ctrl[i * cv + j] = {(R + rr * std::cos(v)) * std::cos(u), rr * std::sin(v) + 0.2 * std::sin(2.0 * u),
                          (R + rr * std::cos(v)) * std::sin(u)};
    }
  }
  auto basis = [](double t, double b[4]) {  // uniform cubic B-spline
    const double t2 = t * t, t3 = t2 * t;
    b[0] = (1 - 3 * t + 3 * t2 - t3) / 6;
    b[1] = (4 - 6 * t2 + 3 * t3) / 6;
    b[2] = (1 + 3 * t + 3 * t2 - 3 * t3) / 6;
    b[3] = t3 / 6;
  };
  const uint32_t nu = cu << level, nv = cv << level;
  Mesh m;
  m.name = "bspline_torus";
  for (uint32_t a = 0; a < nu; ++a)
    for (uint32_t c = 0; c < nv; ++c) {
      const double su = double(a) * cu / nu, sv = double(c) * cv / nv;
      const uint32_t iu = static_cast<uint32_t>(su), iv = static_cast<uint32_t>(sv);
      double bu[4], bv[4];
      basis(su - iu, bu);
      basis(sv - iv, bv);
      glm::dvec3 p(0.0);
      for (int x = 0; x < 4; ++x)
        for (int y = 0; y < 4; ++y) p += bu[x] * bv[y] * ctrl[((iu + x) % cu) * cv + (iv + y) % cv];
      m.positions.push_back(glm::vec3(p));
    }
  for (uint32_t a = 0; a < nu; ++a)
    for (uint32_t c = 0; c < nv; ++c) {
      const uint32_t p00 = a * nv + c, p01 = a * nv + (c + 1) % nv, p10 = ((a + 1) % nu) * nv + c,
                     p11 = ((a + 1) % nu) * nv + (c + 1) % nv;
      // Outward: u runs around +y counter-clockwise seen from below, v around the tube.
      m.indices.insert(m.indices.end(), {p00, p01, p10, p01, p11, p10});
    }
  computeNormals(m);
  return m;
}

}  // namespace strata
