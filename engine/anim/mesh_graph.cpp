#include "anim/mesh_graph.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <deque>
#include <string>
#include <unordered_map>

#include "anim/mesh_animation.h"
#include "core/error.h"

namespace strata::anim {

MeshGraph buildMeshGraph(const Eigen::Matrix3Xi& faces, const Eigen::Matrix3Xd& positions) {
  MeshGraph g;
  g.vertexCount = static_cast<int>(positions.cols());
  if (faces.cols() > 0 && (faces.minCoeff() < 0 || faces.maxCoeff() >= positions.cols()))
    throw InputError("mesh graph", "a face index is out of range");
  std::vector<std::uint64_t> keys;
  keys.reserve(static_cast<std::size_t>(faces.cols()) * 3);
  g.vertexArea = Eigen::VectorXd::Zero(positions.cols());
  for (Eigen::Index f = 0; f < faces.cols(); ++f) {
    for (int c = 0; c < 3; ++c) {
      int a = faces(c, f), b = faces((c + 1) % 3, f);
      if (a == b) continue;  // a degenerate face contributes no edge
      if (a > b) std::swap(a, b);
      keys.push_back((static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b));
    }
    const Eigen::Vector3d p0 = positions.col(faces(0, f)), p1 = positions.col(faces(1, f)),
                          p2 = positions.col(faces(2, f));
    const double area = 0.5 * (p1 - p0).cross(p2 - p0).norm();
    if (std::isfinite(area))
      for (int c = 0; c < 3; ++c) g.vertexArea[faces(c, f)] += area / 3.0;
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  g.edges.reserve(keys.size());
  std::vector<int> degree(static_cast<std::size_t>(g.vertexCount), 0);
  for (std::uint64_t k : keys) {
    const int a = static_cast<int>(k >> 32), b = static_cast<int>(k & 0xffffffffu);
    g.edges.emplace_back(a, b);
    ++degree[static_cast<std::size_t>(a)];
    ++degree[static_cast<std::size_t>(b)];
  }
  g.offsets.assign(static_cast<std::size_t>(g.vertexCount) + 1, 0);
  for (int v = 0; v < g.vertexCount; ++v)
    g.offsets[static_cast<std::size_t>(v) + 1] =
        g.offsets[static_cast<std::size_t>(v)] + degree[static_cast<std::size_t>(v)];
  g.neighbours.resize(static_cast<std::size_t>(g.offsets.back()));
  std::vector<int> fill(g.offsets.begin(), g.offsets.end() - 1);
  for (const auto& [a, b] : g.edges) {
    g.neighbours[static_cast<std::size_t>(fill[static_cast<std::size_t>(a)]++)] = b;
    g.neighbours[static_cast<std::size_t>(fill[static_cast<std::size_t>(b)]++)] = a;
  }
  for (int v = 0; v < g.vertexCount; ++v)
    std::sort(g.neighbours.begin() + g.offsets[static_cast<std::size_t>(v)],
              g.neighbours.begin() + g.offsets[static_cast<std::size_t>(v) + 1]);
  return g;
}

MeshGraph buildMeshGraph(const MeshAnimation& anim) { return buildMeshGraph(anim.faces, anim.rest); }

int canonicalize(Partition& p) {
  int maxLabel = -1;
  for (int l : p) {
    if (l < 0) throw InputError("partition", "negative label " + std::to_string(l));
    maxLabel = std::max(maxLabel, l);
  }
  int next = 0;
  if (static_cast<std::size_t>(maxLabel) <= 4 * p.size() + 16) {  // dense labels: a table
    std::vector<int> map(static_cast<std::size_t>(maxLabel) + 1, -1);
    for (int& l : p) {
      int& m = map[static_cast<std::size_t>(l)];
      if (m < 0) m = next++;
      l = m;
    }
  } else {  // sparse labels (e.g. ids from elsewhere): a hash map, never a huge table
    std::unordered_map<int, int> map;
    for (int& l : p) {
      auto [it, fresh] = map.emplace(l, next);
      if (fresh) ++next;
      l = it->second;
    }
  }
  return next;
}

Partition canonical(Partition p) {
  canonicalize(p);
  return p;
}

int labelCount(const Partition& p) {
  int mx = -1;
  for (int l : p) mx = std::max(mx, l);
  return mx + 1;
}

Partition equalLabelComponents(const MeshGraph& g, const std::vector<const Partition*>& parts) {
  for (const Partition* p : parts)
    if (p == nullptr || static_cast<int>(p->size()) != g.vertexCount)
      throw InputError("over-segmentation", "a partition's size differs from the mesh's vertex count");
  const auto same = [&](int a, int b) {
    for (const Partition* p : parts)
      if ((*p)[static_cast<std::size_t>(a)] != (*p)[static_cast<std::size_t>(b)]) return false;
    return true;
  };
  Partition out(static_cast<std::size_t>(g.vertexCount), -1);
  std::vector<int> queue;
  queue.reserve(static_cast<std::size_t>(g.vertexCount));
  int next = 0;
  for (int s = 0; s < g.vertexCount; ++s) {
    if (out[static_cast<std::size_t>(s)] >= 0) continue;
    out[static_cast<std::size_t>(s)] = next;
    queue.clear();
    queue.push_back(s);
    for (std::size_t q = 0; q < queue.size(); ++q) {  // each vertex enters once: bounded by V
      const int v = queue[q];
      g.forNeighbours(v, [&](int w) {
        if (out[static_cast<std::size_t>(w)] < 0 && same(v, w)) {
          out[static_cast<std::size_t>(w)] = next;
          queue.push_back(w);
        }
      });
    }
    ++next;
  }
  return out;
}

bool labelsConnected(const MeshGraph& g, const Partition& p) {
  const Partition comps = equalLabelComponents(g, {&p});
  return labelCount(comps) == labelCount(canonical(p));
}

std::vector<double> labelAreas(const MeshGraph& g, const Partition& p, int count) {
  std::vector<double> a(static_cast<std::size_t>(std::max(count, 0)), 0.0);
  for (int v = 0; v < g.vertexCount; ++v)
    a[static_cast<std::size_t>(p[static_cast<std::size_t>(v)])] += g.vertexArea[v];
  return a;
}

std::vector<std::pair<int, int>> labelAdjacency(const MeshGraph& g, const Partition& p) {
  std::vector<std::uint64_t> keys;
  for (const auto& [u, v] : g.edges) {
    int a = p[static_cast<std::size_t>(u)], b = p[static_cast<std::size_t>(v)];
    if (a == b) continue;
    if (a > b) std::swap(a, b);
    keys.push_back((static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b));
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<std::pair<int, int>> out;
  out.reserve(keys.size());
  for (std::uint64_t k : keys) out.emplace_back(static_cast<int>(k >> 32), static_cast<int>(k & 0xffffffffu));
  return out;
}

}  // namespace strata::anim
