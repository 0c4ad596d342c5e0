#include "anim/p2p_cleaning.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>

#include "core/error.h"

namespace strata::anim {

CleaningContext prepareCleaning(const MeshGraph& g, const std::vector<Partition>& posePartitions,
                                const OverSegmentation& os) {
  if (os.levels.size() != posePartitions.size() + 1)
    throw InputError("p2p-cleaning", "the over-segmentation has " + std::to_string(os.levels.size()) + " levels for " +
                                         std::to_string(posePartitions.size()) + " poses");
  CleaningContext c;
  c.graph = &g;
  c.os = &os;
  for (std::size_t p = 0; p < posePartitions.size(); ++p) {
    if (static_cast<int>(posePartitions[p].size()) != g.vertexCount)
      throw InputError("p2p-cleaning", "pose " + std::to_string(p) + "'s partition size differs from the vertex count");
    c.poses.push_back(canonical(posePartitions[p]));
    c.clusterArea.push_back(labelAreas(g, c.poses.back(), labelCount(c.poses.back())));
    c.levelArea.push_back(labelAreas(g, os.levels[p], labelCount(os.levels[p])));
  }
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

  Partition cur = os.segments();
  int r = canonicalize(cur);
  for (int p = static_cast<int>(poses.size()) - 1; p >= 0; --p) {
    const Partition& lab = poses[static_cast<std::size_t>(p)];
    const Partition& lev = os.levels[static_cast<std::size_t>(p)];  // segment(., p-1) in the thesis' 1-based poses
    // OS(A).computeArea() and the segments' cav[p] and prefix segment (uniform per segment:
    // every segment so far is connected with equal cav[1, p]).
    std::vector<double> area(static_cast<std::size_t>(r), 0.0);
    std::vector<int> segLab(static_cast<std::size_t>(r), -1), segLev(static_cast<std::size_t>(r), -1),
        key(static_cast<std::size_t>(r), -1);
    for (int v = 0; v < g.vertexCount; ++v) {
      const auto s = static_cast<std::size_t>(cur[static_cast<std::size_t>(v)]);
      area[s] += g.vertexArea[v];
      if (key[s] < 0) {
        key[s] = v;
        segLab[s] = lab[static_cast<std::size_t>(v)];
        segLev[s] = lev[static_cast<std::size_t>(v)];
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
    std::vector<std::pair<int, int>> adj = labelAdjacency(g, cur);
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
    for (int& s : cur) s = uf.find(s);
    r = canonicalize(cur);
  }
  if (stats) *stats = st;
  return cur;
}

}  // namespace strata::anim
