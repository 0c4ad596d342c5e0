#include "anim/oversegmentation.h"

#include <algorithm>
#include <string>

#include "core/error.h"

namespace strata::anim {

namespace {
void checkSize(const MeshGraph& g, const Partition& p, const char* what) {
  if (static_cast<int>(p.size()) != g.vertexCount)
    throw InputError(what, "partition has " + std::to_string(p.size()) + " labels, the mesh " +
                               std::to_string(g.vertexCount) + " vertices");
  for (int l : p)
    if (l < 0) throw InputError(what, "partition has a negative label");
}
const Partition& meshComponentsSeed(const MeshGraph& g, Partition& storage) {
  storage.assign(static_cast<std::size_t>(g.vertexCount), 0);
  return storage;
}
}  // namespace

Partition overSegment(const MeshGraph& g, const std::vector<Partition>& posePartitions) {
  std::vector<const Partition*> parts;
  for (const Partition& p : posePartitions) {
    checkSize(g, p, "over-segmentation");
    parts.push_back(&p);
  }
  Partition zero;
  if (parts.empty()) parts.push_back(&meshComponentsSeed(g, zero));
  // Alg. 3.1: BFS from every unlabelled vertex along edges whose two ends have equal CAV.
  return equalLabelComponents(g, parts);
}

Partition join(const MeshGraph& g, const Partition& a, const Partition& b) {
  checkSize(g, a, "join");
  checkSize(g, b, "join");
  return equalLabelComponents(g, {&a, &b});
}

namespace {
// Union-find over vertices, reset per level (path halving; union by smaller index keeps
// each root the smallest vertex of its set, so labels come out in first-occurrence order).
struct VertexSets {
  std::vector<int> parent;
  int find(int x) {
    while (parent[static_cast<std::size_t>(x)] != x) {
      const int p = parent[static_cast<std::size_t>(x)];
      parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(p)];
      x = p;
    }
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b) std::swap(a, b);
    parent[static_cast<std::size_t>(a)] = b;
  }
};
}  // namespace

OverSegmentation overSegmentLevels(const MeshGraph& g, const std::vector<Partition>& posePartitions) {
  for (const Partition& p : posePartitions) checkSize(g, p, "over-segmentation");
  // Alg. 3.1 for every prefix at once. Level i's segments are the connected components of
  // the edges whose two ends have equal labels in poses 0 .. i-1 (Def. 3.2-3.3); an edge
  // of level i is an edge of level i-1 whose ends agree in pose i-1, so the edge set only
  // shrinks: each level filters the previous level's edges (O(live edges)) and labels the
  // components by union-find. Labels are numbered in order of each segment's smallest
  // vertex, as the BFS of equalLabelComponents numbers them (identical partitions).
  OverSegmentation os;
  os.levels.reserve(posePartitions.size() + 1);
  const auto n = static_cast<std::size_t>(g.vertexCount);
  std::vector<std::pair<int, int>> live = g.edges;
  VertexSets sets;
  std::vector<int> label(n, -1);
  const auto components = [&] {
    sets.parent.resize(n);
    for (std::size_t v = 0; v < n; ++v) sets.parent[v] = static_cast<int>(v);
    for (const auto& [u, v] : live) sets.unite(u, v);
    Partition out(n);
    int next = 0;
    for (std::size_t v = 0; v < n; ++v) {
      const int r = sets.find(static_cast<int>(v));  // r <= v: its label is set first
      int& l = label[static_cast<std::size_t>(r)];
      if (static_cast<std::size_t>(r) == v) l = next++;
      out[v] = l;
    }
    return out;
  };
  os.levels.push_back(components());
  for (const Partition& p : posePartitions) {
    live.erase(std::remove_if(live.begin(), live.end(),
                              [&](const std::pair<int, int>& e) {
                                return p[static_cast<std::size_t>(e.first)] != p[static_cast<std::size_t>(e.second)];
                              }),
               live.end());
    os.levels.push_back(components());
  }
  return os;
}

RealtimeSegmenter::RealtimeSegmenter(const MeshGraph& g) : g_(&g) { os_ = overSegmentLevels(g, {}); }

void RealtimeSegmenter::addPose(const Partition& posePartition) {
  checkSize(*g_, posePartition, "real-time segmentation");
  poses_.push_back(posePartition);
  os_.levels.push_back(join(*g_, os_.levels.back(), posePartition));
}

std::vector<Partition> variableSegmentation(const MeshGraph& g, const std::vector<Partition>& posePartitions) {
  std::vector<Partition> out;
  out.reserve(posePartitions.size());
  for (std::size_t t = 0; t < posePartitions.size(); ++t) {
    checkSize(g, posePartitions[t], "variable segmentation");
    out.push_back(t + 1 < posePartitions.size() ? join(g, posePartitions[t], posePartitions[t + 1])
                                                : equalLabelComponents(g, {&posePartitions[t]}));
  }
  return out;
}

Partition combineSegmentations(const MeshGraph& gA, const Partition& segA, const Partition& segB,
                               const std::vector<int>& bToA) {
  checkSize(gA, segA, "combine segmentations");
  if (segB.size() != bToA.size() || static_cast<int>(bToA.size()) != gA.vertexCount)
    throw InputError("combine segmentations", "the vertex map must map every vertex of B to one of A (sizes differ)");
  std::vector<char> hit(bToA.size(), 0);
  Partition moved(bToA.size(), -1);
  for (std::size_t v = 0; v < bToA.size(); ++v) {
    const int a = bToA[v];
    if (a < 0 || a >= gA.vertexCount) throw InputError("combine segmentations", "vertex map target out of range");
    if (hit[static_cast<std::size_t>(a)])
      throw InputError("combine segmentations",
                       "vertex map is not bijective (vertex " + std::to_string(a) + " hit twice)");
    hit[static_cast<std::size_t>(a)] = 1;
    moved[static_cast<std::size_t>(a)] = segB[v];
  }
  return join(gA, segA, moved);
}

Partition editSegmentation(const MeshGraph& g, const Partition& finalSegmentation, const Partition& editedPose) {
  return join(g, finalSegmentation, editedPose);
}

}  // namespace strata::anim
