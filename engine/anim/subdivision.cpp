#include "anim/subdivision.h"

#include <algorithm>
#include <unordered_map>
#include <vector>

#include "core/error.h"

namespace strata::anim {

namespace {

std::uint64_t edgeKey(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}

// Splits the edges in `split` (keys) at their midpoints, in every pose.
MeshAnimation splitEdges(const MeshAnimation& in, const std::vector<std::uint64_t>& split) {
  std::unordered_map<std::uint64_t, int> mid;
  mid.reserve(split.size() * 2);
  const int V = in.vertexCount();
  int next = V;
  for (std::uint64_t k : split)
    if (mid.emplace(k, next).second) ++next;
  MeshAnimation out;
  out.name = in.name;
  const auto refine = [&](const Eigen::Matrix3Xd& x) {
    Eigen::Matrix3Xd y(3, next);
    y.leftCols(V) = x;
    for (const auto& [k, m] : mid)
      y.col(m) = 0.5 * (x.col(static_cast<int>(k >> 32)) + x.col(static_cast<int>(k & 0xffffffffu)));
    return y;
  };
  out.rest = refine(in.rest);
  for (const auto& p : in.poses) out.poses.push_back(refine(p));
  std::vector<Eigen::Vector3i> tris;
  tris.reserve(static_cast<std::size_t>(in.faceCount()) * 4);
  for (int f = 0; f < in.faceCount(); ++f) {
    const int v[3] = {in.faces(0, f), in.faces(1, f), in.faces(2, f)};
    int m[3];  // midpoint of edge (v[i], v[i+1]) or -1
    int count = 0;
    for (int i = 0; i < 3; ++i) {
      auto it = mid.find(edgeKey(v[i], v[(i + 1) % 3]));
      m[i] = it == mid.end() ? -1 : it->second;
      count += m[i] >= 0;
    }
    if (count == 0) {
      tris.emplace_back(v[0], v[1], v[2]);
    } else if (count == 3) {
      tris.emplace_back(v[0], m[0], m[2]);
      tris.emplace_back(m[0], v[1], m[1]);
      tris.emplace_back(m[2], m[1], v[2]);
      tris.emplace_back(m[0], m[1], m[2]);
    } else if (count == 1) {
      const int i = m[0] >= 0 ? 0 : (m[1] >= 0 ? 1 : 2);  // split edge (v[i], v[i+1]), opposite v[i+2]
      tris.emplace_back(v[i], m[i], v[(i + 2) % 3]);
      tris.emplace_back(m[i], v[(i + 1) % 3], v[(i + 2) % 3]);
    } else {
      const int i = m[0] < 0 ? 0 : (m[1] < 0 ? 1 : 2);  // the unsplit edge is (v[i], v[i+1])
      const int a = v[i], b = v[(i + 1) % 3], c = v[(i + 2) % 3];
      const int mbc = m[(i + 1) % 3], mca = m[(i + 2) % 3];
      tris.emplace_back(mbc, c, mca);  // corner c cut off
      tris.emplace_back(a, b, mbc);    // the quad a b mbc mca in two
      tris.emplace_back(a, mbc, mca);
    }
  }
  out.faces.resize(3, static_cast<Eigen::Index>(tris.size()));
  for (std::size_t i = 0; i < tris.size(); ++i) out.faces.col(static_cast<Eigen::Index>(i)) = tris[i];
  return out;
}

std::vector<std::uint64_t> allEdges(const MeshAnimation& a) {
  std::vector<std::uint64_t> e;
  for (int f = 0; f < a.faceCount(); ++f)
    for (int i = 0; i < 3; ++i) e.push_back(edgeKey(a.faces(i, f), a.faces((i + 1) % 3, f)));
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  return e;
}

}  // namespace

MeshAnimation subdivideMidpoint(const MeshAnimation& anim) {
  validateAnimation(anim, "subdivision");
  return splitEdges(anim, allEdges(anim));
}

MeshAnimation subdivideToVertexCount(const MeshAnimation& anim, int target) {
  validateAnimation(anim, "subdivision");
  if (target > 50'000'000) throw InputError("subdivision", "target vertex count over 50M");
  MeshAnimation cur = anim;
  // At most ~25 levels before the target is passed (each at least doubles the vertex count).
  for (int level = 0; level < 32; ++level) {
    std::vector<std::uint64_t> edges = allEdges(cur);
    const long long want = static_cast<long long>(target) - cur.vertexCount();
    if (want <= 0 || edges.empty()) break;
    if (static_cast<long long>(edges.size()) <= want) {
      cur = splitEdges(cur, edges);
      continue;
    }
    const auto len = [&](std::uint64_t k) {
      return (cur.rest.col(static_cast<int>(k >> 32)) - cur.rest.col(static_cast<int>(k & 0xffffffffu))).squaredNorm();
    };
    std::nth_element(edges.begin(), edges.begin() + want, edges.end(),
                     [&](std::uint64_t a, std::uint64_t b) { return len(a) != len(b) ? len(a) > len(b) : a < b; });
    edges.resize(static_cast<std::size_t>(want));
    cur = splitEdges(cur, edges);
    break;
  }
  validateAnimation(cur, "subdivision");
  return cur;
}

}  // namespace strata::anim
