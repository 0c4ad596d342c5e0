#include "anim/p2p_cleaning.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>

#include "anim/parallel.h"
#include "core/error.h"

namespace strata::anim {

CleaningContext prepareCleaning(const MeshGraph& g, const std::vector<Partition>& posePartitions,
                                const OverSegmentation& os, int threads) {
  if (os.levels.size() != posePartitions.size() + 1)
    throw InputError("p2p-cleaning", "the over-segmentation has " + std::to_string(os.levels.size()) + " levels for " +
                                         std::to_string(posePartitions.size()) + " poses");
  CleaningContext c;
  c.graph = &g;
  c.os = &os;
  for (std::size_t p = 0; p < posePartitions.size(); ++p)
    if (static_cast<int>(posePartitions[p].size()) != g.vertexCount)
      throw InputError("p2p-cleaning", "pose " + std::to_string(p) + "'s partition size differs from the vertex count");
  const std::size_t n = posePartitions.size();
  c.poses.resize(n);
  c.clusterArea.resize(n);
  c.levelArea.resize(n);
  parallelFor(static_cast<int>(n), threads, [&](int i) {  // poses are independent
    const auto p = static_cast<std::size_t>(i);
    c.poses[p] = canonical(posePartitions[p]);
    c.clusterArea[p] = labelAreas(g, c.poses[p], labelCount(c.poses[p]));
    c.levelArea[p] = labelAreas(g, os.levels[p], labelCount(os.levels[p]));
  });
  return c;
}

namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(static_cast<std::size_t>(n)) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    int r = x;
    while (parent[static_cast<std::size_t>(r)] != r) r = parent[static_cast<std::size_t>(r)];
    while (parent[static_cast<std::size_t>(x)] != r) {  // path compression
      const int n = parent[static_cast<std::size_t>(x)];
      parent[static_cast<std::size_t>(x)] = r;
      x = n;
    }
    return r;
  }
};

}  // namespace

Partition p2pClean(const CleaningContext& ctx, const CleaningOptions& o, CleaningStats* stats) {
  if (!(o.h >= 0.0 && o.h <= 1.0)) throw InputError("p2p-cleaning", "h must be in [0, 1]");
  if (ctx.graph == nullptr || ctx.os == nullptr || ctx.os->levels.size() != ctx.poses.size() + 1)
    throw InputError("p2p-cleaning", "context not prepared");
  const MeshGraph& g = *ctx.graph;
  const std::vector<Partition>& poses = ctx.poses;
  const OverSegmentation& os = *ctx.os;
  std::mt19937_64 rng(o.shuffleSeed);
  CleaningStats st;

  // The cleaning only ever merges whole segments of OS(A), so it runs on them: `base` is
  // OS(A) per vertex (canonical: labels in order of their first vertex), `toCur` maps each
  // OS(A) segment to its current group. Everything below is what the per-vertex version
  // computed (same values, same order of floating-point sums), at O(segments) per pose
  // except the one area pass over the vertices (issue 17).
  const Partition base = canonical(os.segments());
  const int segments = labelCount(base);
  std::vector<int> firstVertex(static_cast<std::size_t>(segments), -1);
  for (int v = 0; v < g.vertexCount; ++v) {
    int& f = firstVertex[static_cast<std::size_t>(base[static_cast<std::size_t>(v)])];
    if (f < 0) f = v;
  }
  std::vector<int> toCur(static_cast<std::size_t>(segments));
  std::iota(toCur.begin(), toCur.end(), 0);
  int r = segments;
  // Pairs of OS(A) segments that share a mesh edge (labelAdjacency of OS(A)); the current
  // adjacency is their image under toCur. Pairs inside one group are dropped as groups merge.
  std::vector<std::pair<int, int>> basePairs = labelAdjacency(g, base);
  for (int p = static_cast<int>(poses.size()) - 1; p >= 0; --p) {
    const Partition& lab = poses[static_cast<std::size_t>(p)];
    const Partition& lev = os.levels[static_cast<std::size_t>(p)];  // segment(., p-1) in the thesis' 1-based poses
    // OS(A).computeArea() and the segments' cav[p] and prefix segment (uniform per segment:
    // every segment so far is connected with equal cav[1, p]).
    std::vector<double> area(static_cast<std::size_t>(r), 0.0);
    std::vector<int> segLab(static_cast<std::size_t>(r), -1), segLev(static_cast<std::size_t>(r), -1),
        key(static_cast<std::size_t>(r), -1);
    for (int v = 0; v < g.vertexCount; ++v)  // vertex order: the sums of the per-vertex version
      area[static_cast<std::size_t>(toCur[static_cast<std::size_t>(base[static_cast<std::size_t>(v)])])] +=
          g.vertexArea[v];
    // A group's first vertex is the first vertex of its lowest OS(A) segment (first vertices
    // grow with the canonical labels).
    for (int b = 0; b < segments; ++b) {
      const auto sg = static_cast<std::size_t>(toCur[static_cast<std::size_t>(b)]);
      if (key[sg] < 0) {
        const int v = firstVertex[static_cast<std::size_t>(b)];
        key[sg] = v;
        segLab[sg] = lab[static_cast<std::size_t>(v)];
        segLev[sg] = lev[static_cast<std::size_t>(v)];
      }
    }
    std::vector<char> eligible(static_cast<std::size_t>(r), 0);
    for (std::size_t s = 0; s < static_cast<std::size_t>(r); ++s) {
      const double aC = ctx.clusterArea[static_cast<std::size_t>(p)][static_cast<std::size_t>(segLab[s])];
      const double aL = ctx.levelArea[static_cast<std::size_t>(p)][static_cast<std::size_t>(segLev[s])];
      eligible[s] = area[s] <= o.h * aC && area[s] <= o.h * aL;  // eq. 3.1, 3.2 (Clean() of Alg. 3.2)
    }
    const auto larger = [&](int a, int b) {  // a's identity beats b's: larger area, then smaller first vertex
      const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
      return area[ua] != area[ub] ? area[ua] > area[ub] : key[ua] < key[ub];
    };
    // The pairs of current groups sharing an edge. A round's choice of S_B for each S_A is
    // a maximum under a strict order (larger()), so neither the order of the pairs nor
    // repeats change it: without shuffling the image of basePairs is used as it is. With a
    // shuffle seed the list is made exactly labelAdjacency(g, cur) (sorted, unique), so the
    // shuffled visiting order (Lemma 3.1's test) stays what it was.
    std::vector<std::pair<int, int>> adj;
    adj.reserve(basePairs.size());
    for (const auto& [b0, b1] : basePairs) {
      const int a = toCur[static_cast<std::size_t>(b0)], b = toCur[static_cast<std::size_t>(b1)];
      adj.emplace_back(std::min(a, b), std::max(a, b));
    }
    if (o.shuffleSeed != 0) {
      std::sort(adj.begin(), adj.end());
      adj.erase(std::unique(adj.begin(), adj.end()), adj.end());
    }
    UnionFind uf(r);
    std::vector<int> identity(static_cast<std::size_t>(r));  // per root: the member whose cav and area the group has
    std::iota(identity.begin(), identity.end(), 0);
    std::vector<int> best(static_cast<std::size_t>(r), -1);
    std::vector<int> order(static_cast<std::size_t>(r));
    std::iota(order.begin(), order.end(), 0);
    // Each round merges at least one group or stops: at most r rounds.
    const int rounds = o.maxRounds > 0 ? std::min(o.maxRounds, r) : r;
    for (int round = 0; round < rounds; ++round) {
      if (o.shuffleSeed != 0) {
        std::shuffle(adj.begin(), adj.end(), rng);
        std::shuffle(order.begin(), order.end(), rng);
      }
      std::fill(best.begin(), best.end(), -1);
      for (const auto& [s0, s1] : adj) {
        const int ra = uf.find(s0), rb = uf.find(s1);
        if (ra == rb) continue;
        for (int dir = 0; dir < 2; ++dir) {
          const int a = dir == 0 ? ra : rb, b = dir == 0 ? rb : ra;  // candidate S_A = a, S_B = b
          const int ia = identity[static_cast<std::size_t>(a)], ib = identity[static_cast<std::size_t>(b)];
          if (!eligible[static_cast<std::size_t>(ia)]) continue;
          if (segLev[static_cast<std::size_t>(ia)] != segLev[static_cast<std::size_t>(ib)]) continue;  // eq. 3.3
          if (segLab[static_cast<std::size_t>(ia)] == segLab[static_cast<std::size_t>(ib)]) continue;  // eq. 3.3
          if (!(area[static_cast<std::size_t>(ib)] > area[static_cast<std::size_t>(ia)])) continue;    // eq. 3.4
          int& cand = best[static_cast<std::size_t>(a)];
          if (cand < 0 || larger(ib, identity[static_cast<std::size_t>(cand)])) cand = b;
        }
      }
      int merged = 0;
      for (int a : order) {
        const int b = best[static_cast<std::size_t>(a)];
        if (b < 0) continue;
        const int ra = uf.find(a), rb = uf.find(b);
        if (ra == rb) continue;
        const int ia = identity[static_cast<std::size_t>(ra)], ib = identity[static_cast<std::size_t>(rb)];
        uf.parent[static_cast<std::size_t>(ra)] = rb;
        identity[static_cast<std::size_t>(rb)] = larger(ia, ib) ? ia : ib;  // the forest's root is its largest member
        ++merged;
      }
      st.reductions += merged;
      if (merged == 0) break;
      ++st.rounds;
    }
    for (int& c : toCur) c = uf.find(c);
    r = canonicalize(toCur);  // first occurrence over OS(A) labels = over vertices
    basePairs.erase(std::remove_if(basePairs.begin(), basePairs.end(),
                                   [&](const std::pair<int, int>& e) {
                                     return toCur[static_cast<std::size_t>(e.first)] ==
                                            toCur[static_cast<std::size_t>(e.second)];
                                   }),
                    basePairs.end());
  }
  Partition cur(base.size());
  for (std::size_t v = 0; v < base.size(); ++v) cur[v] = toCur[static_cast<std::size_t>(base[v])];
  if (stats) *stats = st;
  return cur;
}

}  // namespace strata::anim
