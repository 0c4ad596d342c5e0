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
  const auto V = static_cast<std::size_t>(g.vertexCount);
  for (std::size_t p = 0; p < posePartitions.size(); ++p)
    if (posePartitions[p].size() != V || os.levels[p].size() != V)
      throw InputError("p2p-cleaning", "pose " + std::to_string(p) + "'s partition size differs from the vertex count");
  if (os.segments().size() != V)
    throw InputError("p2p-cleaning", "the over-segmentation's size differs from the vertex count");
  const std::size_t n = posePartitions.size();
  c.poseCount = static_cast<int>(n);
  // OS(A) and what the cleaning reads of its segments: first vertices, areas (vertex-order
  // sums, as OS(A).computeArea() of Alg. 3.2 gives them before any merge), adjacent pairs,
  // and the runs of consecutive vertices in one segment (to re-sum merged groups in order).
  c.base = os.segments();
  c.segments = canonicalize(c.base);
  const auto S = static_cast<std::size_t>(c.segments);
  c.firstVertex.assign(S, -1);
  for (std::size_t v = 0; v < V; ++v) {
    int& f = c.firstVertex[static_cast<std::size_t>(c.base[v])];
    if (f < 0) f = static_cast<int>(v);
    if (v == 0 || c.base[v] != c.base[v - 1]) c.runs.emplace_back(static_cast<int>(v), c.base[v]);
  }
  c.segmentArea = labelAreas(g, c.base, c.segments);
  c.totalArea = g.vertexArea.sum();
  c.segmentPairs = labelAdjacency(g, c.base);
  c.clusterArea.resize(n);
  c.levelArea.resize(n);
  c.segmentCluster.resize(n);
  c.segmentLevel.resize(n);
  parallelFor(static_cast<int>(n), threads, [&](int i) {  // poses are independent
    const auto p = static_cast<std::size_t>(i);
    const Partition& lab = posePartitions[p];
    const Partition& lev = os.levels[p];
    std::vector<int>& sc = c.segmentCluster[p];
    std::vector<int>& sl = c.segmentLevel[p];
    sc.resize(S);
    sl.resize(S);
    int hi = -1, levHi = -1;
    for (std::size_t b = 0; b < S; ++b) {
      const auto v = static_cast<std::size_t>(c.firstVertex[b]);
      sc[b] = lab[v];
      sl[b] = lev[v];
      hi = std::max(hi, sc[b]);
      levHi = std::max(levHi, sl[b]);
    }
    // The per-label areas, in vertex order as labelAreas sums them. Cluster labels are used as
    // given (eq. 3.1 only compares them and sums per label). Every vertex shares its OS(A)
    // segment's labels (Def. 3.3), so the labels at the first vertices bound them all and the
    // sums can run along the runs of OS(A) segments, each label's sum still in vertex order.
    // A vertex whose labels are not its segment's (an over-segmentation that does not belong
    // to these poses) or a label outside the table (negative, very sparse) takes the general
    // path below.
    std::vector<double>& ca = c.clusterArea[p];
    std::vector<double>& la = c.levelArea[p];
    const double* va = g.vertexArea.data();
    const auto runSums = [&] {
      ca.assign(static_cast<std::size_t>(hi) + 1, 0.0);
      la.assign(static_cast<std::size_t>(levHi) + 1, 0.0);
      const int *cl = lab.data(), *lv = lev.data();
      for (std::size_t k = 0; k < c.runs.size(); ++k) {
        const auto b = static_cast<std::size_t>(c.runs[k].second);
        const int l = sc[b], m = sl[b];
        const auto v0 = static_cast<std::size_t>(c.runs[k].first);
        const std::size_t v1 = k + 1 < c.runs.size() ? static_cast<std::size_t>(c.runs[k + 1].first) : V;
        double sumC = ca[static_cast<std::size_t>(l)], sumL = la[static_cast<std::size_t>(m)];
        bool same = true;
        for (std::size_t v = v0; v < v1; ++v) {
          same &= (cl[v] == l) & (lv[v] == m);
          sumC += va[v];
          sumL += va[v];
        }
        if (!same) return false;
        ca[static_cast<std::size_t>(l)] = sumC;
        la[static_cast<std::size_t>(m)] = sumL;
      }
      return true;
    };
    const auto sums = [&](const Partition& clusters, int clusterHi) {
      ca.assign(static_cast<std::size_t>(clusterHi) + 1, 0.0);
      la.assign(static_cast<std::size_t>(levHi) + 1, 0.0);
      for (std::size_t v = 0; v < V; ++v) {
        const auto l = static_cast<std::size_t>(static_cast<unsigned>(clusters[v]));
        const auto m = static_cast<std::size_t>(static_cast<unsigned>(lev[v]));
        if (l >= ca.size() || m >= la.size()) return false;
        ca[l] += va[v];
        la[m] += va[v];
      }
      return true;
    };
    if (hi >= 0 && levHi >= 0 && static_cast<std::size_t>(hi) <= 4 * V + 16 && (runSums() || sums(lab, hi))) return;
    for (int l : lev)
      if (l < 0)
        throw InputError("p2p-cleaning", "over-segmentation level " + std::to_string(p) + " has a negative label");
    levHi = labelCount(lev) - 1;
    // Cluster labels relabelled 0..k-1 (same sets, same sums; throws on a negative label).
    const Partition relabelled = canonical(lab);
    sums(relabelled, labelCount(relabelled) - 1);
    for (std::size_t b = 0; b < S; ++b) sc[b] = relabelled[static_cast<std::size_t>(c.firstVertex[b])];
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

// Sorts pairs (a < b, both < count) by (a, b) and drops repeats: two stable counting passes
// (by b, then by a), O(pairs + count).
void sortUniquePairs(std::vector<std::pair<int, int>>& pairs, int count, std::vector<std::pair<int, int>>& scratch,
                     std::vector<int>& counts) {
  scratch.resize(pairs.size());
  const auto pass = [&](const std::vector<std::pair<int, int>>& in, std::vector<std::pair<int, int>>& out,
                        bool byFirst) {
    counts.assign(static_cast<std::size_t>(count) + 1, 0);
    for (const auto& e : in) ++counts[static_cast<std::size_t>(byFirst ? e.first : e.second) + 1];
    for (int i = 0; i < count; ++i) counts[static_cast<std::size_t>(i) + 1] += counts[static_cast<std::size_t>(i)];
    for (const auto& e : in)
      out[static_cast<std::size_t>(counts[static_cast<std::size_t>(byFirst ? e.first : e.second)]++)] = e;
  };
  pass(pairs, scratch, false);
  pass(scratch, pairs, true);
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
}

}  // namespace

Partition p2pClean(const CleaningContext& ctx, const CleaningOptions& o, CleaningStats* stats) {
  if (!(o.h >= 0.0 && o.h <= 1.0)) throw InputError("p2p-cleaning", "h must be in [0, 1]");
  if (ctx.graph == nullptr || ctx.os == nullptr ||
      ctx.os->levels.size() != static_cast<std::size_t>(ctx.poseCount) + 1 ||
      ctx.base.size() != static_cast<std::size_t>(ctx.graph->vertexCount))
    throw InputError("p2p-cleaning", "context not prepared");
  const MeshGraph& g = *ctx.graph;
  std::mt19937_64 rng(o.shuffleSeed);
  CleaningStats st;

  // The cleaning only ever merges whole segments of OS(A), so it runs on them: `toCur` maps
  // each OS(A) segment (ctx.base, labels in order of their first vertex) to its current
  // group; groups are numbered in order of their first OS(A) segment (= of their first
  // vertex). Everything below is what the per-vertex version computed (same values, same
  // order of floating-point sums; the test suite compares the two): per pose
  // O(groups + group pairs), plus, after a pose that merged groups, one walk over the vertex
  // runs that re-sums the merged groups' areas in vertex order (a group whose vertex set did
  // not change keeps its area: the same sum) (issue 17).
  const int segments = ctx.segments;
  const auto S = static_cast<std::size_t>(segments);
  std::vector<int> toCur(S);
  std::iota(toCur.begin(), toCur.end(), 0);
  int r = segments;
  std::vector<double> area = ctx.segmentArea;  // per group: OS(A).computeArea()
  std::vector<int> groupFirst(S);              // per group: its first (smallest) OS(A) segment
  std::iota(groupFirst.begin(), groupFirst.end(), 0);
  // The pairs of groups that share a mesh edge, sorted and unique: labelAdjacency(g, cur).
  std::vector<std::pair<int, int>> pairs = ctx.segmentPairs, adj, scratch;
  // A group larger than h times the whole mesh is larger than h times any cluster (eq. 3.1
  // fails) at every pose to come, and groups only grow: it is never S_A again. `limit` has a
  // margin far above the rounding of the area sums (a relative 1e-6 against n * 2^-53).
  const double limit = o.h * ctx.totalArea * (1.0 + 1e-6);
  std::vector<int> counts, oldToNew, members, newFirst;
  std::vector<double> newArea;
  std::vector<char> dirty;
  std::vector<int> segLab(S), segLev(S), key(S), identity(S), best(S), order(S);
  std::vector<char> eligible(S);
  for (int p = ctx.poseCount - 1; p >= 0; --p) {
    const std::vector<int>& segCluster = ctx.segmentCluster[static_cast<std::size_t>(p)];
    const std::vector<int>& segLevel =
        ctx.segmentLevel[static_cast<std::size_t>(p)];  // segment(., p-1) in the thesis' 1-based poses
    const std::vector<double>& clusterArea = ctx.clusterArea[static_cast<std::size_t>(p)];
    const std::vector<double>& levelArea = ctx.levelArea[static_cast<std::size_t>(p)];
    // The groups' cav[p] and prefix segment (uniform per group: every group so far is
    // connected with equal cav[1, p]) at their first vertex, and eq. 3.1, 3.2 (Clean() of
    // Alg. 3.2).
    for (std::size_t s = 0; s < static_cast<std::size_t>(r); ++s) {
      const auto b = static_cast<std::size_t>(groupFirst[s]);
      key[s] = ctx.firstVertex[b];
      segLab[s] = segCluster[b];
      segLev[s] = segLevel[b];
      const double aC = clusterArea[static_cast<std::size_t>(segLab[s])];
      const double aL = levelArea[static_cast<std::size_t>(segLev[s])];
      eligible[s] = area[s] <= o.h * aC && area[s] <= o.h * aL;
    }
    const auto larger = [&](int a, int b) {  // a's identity beats b's: larger area, then smaller first vertex
      const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
      return area[ua] != area[ub] ? area[ua] > area[ub] : key[ua] < key[ub];
    };
    // A round's choice of S_B for each S_A is a maximum under a strict order (larger()), so
    // the order of the pairs does not change it; with a shuffle seed they are visited in a
    // random order (Lemma 3.1's test).
    UnionFind uf(r);
    std::iota(identity.begin(), identity.begin() + r, 0);  // per root: the member whose cav and area the group has
    std::iota(order.begin(), order.begin() + r, 0);
    if (o.shuffleSeed != 0) adj = pairs;
    const std::vector<std::pair<int, int>>& visit = o.shuffleSeed != 0 ? adj : pairs;
    // Each round merges at least one group or stops: at most r rounds.
    const int rounds = o.maxRounds > 0 ? std::min(o.maxRounds, r) : r;
    int mergedInPose = 0;
    for (int round = 0; round < rounds; ++round) {
      if (o.shuffleSeed != 0) {
        std::shuffle(adj.begin(), adj.end(), rng);
        std::shuffle(order.begin(), order.begin() + r, rng);
      }
      std::fill(best.begin(), best.begin() + r, -1);
      // Candidate S_A = a, S_B = b (roots a != b; ia, ib: the members whose cav and area the groups have).
      const auto consider = [&](int a, int b, int ia, int ib) {
        if (!eligible[static_cast<std::size_t>(ia)]) return;
        if (segLev[static_cast<std::size_t>(ia)] != segLev[static_cast<std::size_t>(ib)]) return;  // eq. 3.3
        if (segLab[static_cast<std::size_t>(ia)] == segLab[static_cast<std::size_t>(ib)]) return;  // eq. 3.3
        if (!(area[static_cast<std::size_t>(ib)] > area[static_cast<std::size_t>(ia)])) return;    // eq. 3.4
        int& cand = best[static_cast<std::size_t>(a)];
        if (cand < 0 || larger(ib, identity[static_cast<std::size_t>(cand)])) cand = b;
      };
      if (round == 0) {  // no merge yet: every group is its own root and identity
        for (const auto& [s0, s1] : visit) {
          if (!eligible[static_cast<std::size_t>(s0)] && !eligible[static_cast<std::size_t>(s1)]) continue;
          consider(s0, s1, s0, s1);
          consider(s1, s0, s1, s0);
        }
      } else {
        for (const auto& [s0, s1] : visit) {
          const int ra = uf.find(s0), rb = uf.find(s1);
          if (ra == rb) continue;
          const int ia = identity[static_cast<std::size_t>(ra)], ib = identity[static_cast<std::size_t>(rb)];
          consider(ra, rb, ia, ib);
          consider(rb, ra, ib, ia);
        }
      }
      int merged = 0;
      for (int i = 0; i < r; ++i) {
        const int a = order[static_cast<std::size_t>(i)];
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
      mergedInPose += merged;
      if (merged == 0) break;
      ++st.rounds;
    }
    if (mergedInPose == 0) continue;  // the groups, their areas and pairs stay
    // New groups, numbered by first occurrence over the OS(A) segments (canonicalize), i.e. by
    // first vertex. Old groups are in that order too, so a new group's first member is the
    // first old group mapped to it.
    oldToNew.assign(static_cast<std::size_t>(r), -1);
    int next = 0;
    for (int s = 0; s < r; ++s) {
      const int root = uf.find(s);
      int& nr = oldToNew[static_cast<std::size_t>(root)];
      if (nr < 0) nr = next++;
      oldToNew[static_cast<std::size_t>(s)] = nr;
    }
    members.assign(static_cast<std::size_t>(next), 0);
    newFirst.assign(static_cast<std::size_t>(next), -1);
    newArea.assign(static_cast<std::size_t>(next), 0.0);
    for (int s = 0; s < r; ++s) {
      const auto ng = static_cast<std::size_t>(oldToNew[static_cast<std::size_t>(s)]);
      if (members[ng]++ == 0) {
        newFirst[ng] = groupFirst[static_cast<std::size_t>(s)];
        newArea[ng] = area[static_cast<std::size_t>(s)];
      }
    }
    for (int& c : toCur) c = oldToNew[static_cast<std::size_t>(c)];
    // Merged groups: their vertices' areas summed again in vertex order (run by run).
    dirty.assign(static_cast<std::size_t>(next), 0);
    for (std::size_t ng = 0; ng < static_cast<std::size_t>(next); ++ng)
      if (members[ng] > 1) {
        dirty[ng] = 1;
        newArea[ng] = 0.0;
      }
    for (std::size_t i = 0; i < ctx.runs.size(); ++i) {
      const auto ng = static_cast<std::size_t>(toCur[static_cast<std::size_t>(ctx.runs[i].second)]);
      if (!dirty[ng]) continue;
      const int end = i + 1 < ctx.runs.size() ? ctx.runs[i + 1].first : g.vertexCount;
      double sum = newArea[ng];
      for (int v = ctx.runs[i].first; v < end; ++v) sum += g.vertexArea[v];
      newArea[ng] = sum;
    }
    for (std::size_t ng = 0; ng < static_cast<std::size_t>(next); ++ng) {
      area[ng] = newArea[ng];
      groupFirst[ng] = newFirst[ng];
    }
    // The pairs' image: pairs inside one group are dropped, and without shuffling the pairs
    // of two groups that can never be S_A again (see `limit`); repeats are harmless (a maximum
    // under a strict order). With a shuffle seed the list is made exactly
    // labelAdjacency(g, cur) (sorted, unique), so the shuffled visiting order stays what it was.
    std::size_t kept = 0;
    for (const auto& [a, b] : pairs) {
      const int na = oldToNew[static_cast<std::size_t>(a)], nb = oldToNew[static_cast<std::size_t>(b)];
      if (na == nb) continue;
      if (o.shuffleSeed == 0 && area[static_cast<std::size_t>(na)] > limit &&
          area[static_cast<std::size_t>(nb)] > limit)
        continue;
      pairs[kept++] = {std::min(na, nb), std::max(na, nb)};
    }
    pairs.resize(kept);
    if (o.shuffleSeed != 0) sortUniquePairs(pairs, next, scratch, counts);
    r = next;
  }
  Partition cur(ctx.base.size());
  for (std::size_t v = 0; v < ctx.base.size(); ++v) cur[v] = toCur[static_cast<std::size_t>(ctx.base[v])];
  if (stats) *stats = st;
  return cur;
}

}  // namespace strata::anim
