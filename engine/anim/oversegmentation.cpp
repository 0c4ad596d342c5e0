#include "anim/oversegmentation.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <numeric>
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
// Union-find with union by smaller index (each root is the smallest element of its set)
// and path halving.
struct MinRootSets {
  std::vector<int> parent;
  explicit MinRootSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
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

// The clustering animation vectors (Def. 3.1) vertex-major: row v holds cav(v) = the labels
// of v in poses 0 .. P-1 as T (the narrowest type that holds every label), padded with zeros
// to whole 64-bit words. Comparing two rows word by word gives the first pose in which two
// vertices differ, reading 8 / sizeof(T) poses per word.
template <class T>
struct CavRows {
  std::size_t words = 0;  // per row
  std::vector<std::uint64_t> data;
  CavRows(const std::vector<Partition>& poses, std::size_t n)
      : words((poses.size() * sizeof(T) + 7) / 8), data(n * words, 0) {
    auto* out = reinterpret_cast<T*>(data.data());
    const std::size_t stride = words * 8 / sizeof(T);
    constexpr std::size_t kTile = 256;  // vertices per tile: the tile's rows stay in L1 across poses
    for (std::size_t v0 = 0; v0 < n; v0 += kTile) {
      const std::size_t v1 = std::min(n, v0 + kTile);
      for (std::size_t p = 0; p < poses.size(); ++p) {
        const int* in = poses[p].data();
        for (std::size_t v = v0; v < v1; ++v) out[v * stride + p] = static_cast<T>(in[v]);
      }
    }
  }
  // The number of leading poses on which u and v agree (P when they agree in all).
  int agreeingPoses(int u, int v, int poseCount) const {
    const std::uint64_t* a = data.data() + static_cast<std::size_t>(u) * words;
    const std::uint64_t* b = data.data() + static_cast<std::size_t>(v) * words;
    for (std::size_t w = 0; w < words; ++w) {
      const std::uint64_t x = a[w] ^ b[w];
      if (x == 0) continue;
      const int bit = std::endian::native == std::endian::little ? std::countr_zero(x) : std::countl_zero(x);
      return static_cast<int>(w * 8 / sizeof(T)) + bit / static_cast<int>(8 * sizeof(T));
    }
    return poseCount;
  }
};

// d(e) for every edge: the first pose in which its two ends have different labels (P if none).
template <class T>
std::vector<int> edgeDeathLevels(const MeshGraph& g, const std::vector<Partition>& poses) {
  const CavRows<T> rows(poses, static_cast<std::size_t>(g.vertexCount));
  const int poseCount = static_cast<int>(poses.size());
  std::vector<int> d(g.edges.size());
  for (std::size_t e = 0; e < g.edges.size(); ++e)
    d[e] = rows.agreeingPoses(g.edges[e].first, g.edges[e].second, poseCount);
  return d;
}
}  // namespace

OverSegmentation overSegmentLevels(const MeshGraph& g, const std::vector<Partition>& posePartitions) {
  // Labels: sizes, no negative label, and the narrowest row type (an OR of all labels is
  // negative iff one is, and bounds the largest from above).
  unsigned bound = 0;
  for (const Partition& p : posePartitions) {
    if (static_cast<int>(p.size()) != g.vertexCount) checkSize(g, p, "over-segmentation");
    int bits = 0;
    for (int l : p) bits |= l;
    if (bits < 0) checkSize(g, p, "over-segmentation");  // throws: names the negative label
    bound |= static_cast<unsigned>(bits);
  }
  // Alg. 3.1 for every prefix at once (Def. 3.2-3.3). Level k's segments (the
  // over-segmentation of poses 0 .. k-1) are the connected components of the edges whose two
  // ends have equal labels in poses 0 .. k-1, i.e. of the edges e with d(e) >= k, d(e) the
  // first pose in which e's ends differ (P: none). So the levels are nested (Property 3.1):
  // level P = OS(A) is the components of the edges with d = P, and level k is level k+1 with
  // the OS(A) segments joined along the edges with d = k. One pass over the edges against
  // vertex-major CAV rows gives every d(e); the levels are then built from the last to the
  // first on the OS(A) segment graph (a few hundred nodes) and written out per vertex.
  // Labels are numbered in order of each segment's smallest vertex, as the BFS of
  // equalLabelComponents numbers them (identical partitions, tested).
  const int P = static_cast<int>(posePartitions.size());
  const auto n = static_cast<std::size_t>(g.vertexCount);
  const std::vector<int> death = bound < 0x100u     ? edgeDeathLevels<std::uint8_t>(g, posePartitions)
                                 : bound < 0x10000u ? edgeDeathLevels<std::uint16_t>(g, posePartitions)
                                                    : edgeDeathLevels<std::uint32_t>(g, posePartitions);
  OverSegmentation os;
  os.levels.resize(static_cast<std::size_t>(P) + 1);
  // Level P = OS(A): components of the edges that never die. A root is its set's smallest
  // vertex, so a segment's label is assigned at its first vertex.
  Partition& base = os.levels.back();
  base.resize(n);
  int segments = 0;
  {
    MinRootSets sets(n);
    for (std::size_t e = 0; e < g.edges.size(); ++e)
      if (death[e] == P) sets.unite(g.edges[e].first, g.edges[e].second);
    for (std::size_t v = 0; v < n; ++v) {
      const int r = sets.find(static_cast<int>(v));  // r <= v: its label is set first
      base[v] = static_cast<std::size_t>(r) == v ? segments++ : base[static_cast<std::size_t>(r)];
    }
  }
  // The other edges as OS(A) segment pairs, bucketed by d (counting sort).
  std::vector<int> bucketStart(static_cast<std::size_t>(P) + 1, 0);
  for (std::size_t e = 0; e < g.edges.size(); ++e)
    if (death[e] < P) ++bucketStart[static_cast<std::size_t>(death[e]) + 1];
  for (int k = 0; k < P; ++k) bucketStart[static_cast<std::size_t>(k) + 1] += bucketStart[static_cast<std::size_t>(k)];
  std::vector<std::pair<int, int>> pairs(static_cast<std::size_t>(bucketStart.back()));
  {
    std::vector<int> fill(bucketStart.begin(), bucketStart.end() - 1);
    for (std::size_t e = 0; e < g.edges.size(); ++e)
      if (const int d = death[e]; d < P)
        pairs[static_cast<std::size_t>(fill[static_cast<std::size_t>(d)]++)] = {
            base[static_cast<std::size_t>(g.edges[e].first)], base[static_cast<std::size_t>(g.edges[e].second)]};
  }
  // Levels P-1 .. 0 on the segment graph: segments are numbered by first vertex, so the
  // smallest segment of a group holds the group's smallest vertex.
  MinRootSets groups(static_cast<std::size_t>(segments));
  std::vector<int> groupLabel(static_cast<std::size_t>(segments));
  for (int k = P - 1; k >= 0; --k) {
    const auto b0 = static_cast<std::size_t>(bucketStart[static_cast<std::size_t>(k)]);
    const auto b1 = static_cast<std::size_t>(bucketStart[static_cast<std::size_t>(k) + 1]);
    Partition& level = os.levels[static_cast<std::size_t>(k)];
    if (b0 == b1) {  // no edge dies in pose k: level k is level k+1
      level = os.levels[static_cast<std::size_t>(k) + 1];
      continue;
    }
    for (std::size_t i = b0; i < b1; ++i) groups.unite(pairs[i].first, pairs[i].second);
    int next = 0;
    for (int s = 0; s < segments; ++s) {
      const int r = groups.find(s);
      groupLabel[static_cast<std::size_t>(s)] = r == s ? next++ : groupLabel[static_cast<std::size_t>(r)];
    }
    level.resize(n);
    for (std::size_t v = 0; v < n; ++v) level[v] = groupLabel[static_cast<std::size_t>(base[v])];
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
