// The fast over-segmentation and p2p-cleaning (issue 17) against straightforward reference
// implementations written from the thesis' definitions: every prefix level by one BFS per
// level (Alg. 3.1, Def. 3.3: equalLabelComponents), and the cleaning vertex by vertex (Alg.
// 3.2, eq. 3.1-3.4: per pose the areas summed over the vertices, the segment adjacency from
// the mesh edges, the pointer forest of SEGMENTATION.md's reduction order). The labels must
// be identical, not only the same partitions: segment ids are written out and compared.
#include <algorithm>
#include <filesystem>
#include <numeric>
#include <random>

#include <gtest/gtest.h>

#include "anim/clustering.h"
#include "anim/features.h"
#include "anim/gltf_animation.h"
#include "anim/mesh_animation.h"
#include "anim/oversegmentation.h"
#include "anim/p2p_cleaning.h"
#include "anim/procedural.h"
#include "core/error.h"

namespace fs = std::filesystem;
using namespace strata::anim;

namespace {

// Level i = the over-segmentation of poses 0 .. i-1 by one BFS (level 0: mesh components).
std::vector<Partition> referenceLevels(const MeshGraph& g, const std::vector<Partition>& poses) {
  std::vector<Partition> levels;
  const Partition zero(static_cast<std::size_t>(g.vertexCount), 0);
  levels.push_back(equalLabelComponents(g, {&zero}));
  std::vector<const Partition*> prefix;
  for (const Partition& p : poses) {
    prefix.push_back(&p);
    levels.push_back(equalLabelComponents(g, prefix));
  }
  return levels;
}

struct ReferenceResult {
  Partition segments;
  int reductions = 0, rounds = 0;
};

// Alg. 3.2 per vertex: from the last pose to the first, the current segments' areas (summed
// over the vertices in vertex order), cav[p] and prefix segment at their first vertex,
// eligibility (eq. 3.1, 3.2), and in each round every eligible S_A points to its largest
// neighbour S_B with equal prefix segment, different cav[p] and larger area (eq. 3.3, 3.4;
// ties to the smaller first vertex); the pointers are applied together, a merged group
// keeping the cav and area of its largest member.
ReferenceResult referenceClean(const MeshGraph& g, const std::vector<Partition>& poses,
                               const std::vector<Partition>& levels, double h, int maxRounds) {
  ReferenceResult out;
  Partition cur = canonical(levels.back());
  for (int p = static_cast<int>(poses.size()) - 1; p >= 0; --p) {
    const Partition lab = canonical(poses[static_cast<std::size_t>(p)]);
    const Partition& lev = levels[static_cast<std::size_t>(p)];
    const std::vector<double> clusterArea = labelAreas(g, lab, labelCount(lab));
    const std::vector<double> levelArea = labelAreas(g, lev, labelCount(lev));
    const int r = canonicalize(cur);
    const std::vector<double> area = labelAreas(g, cur, r);
    std::vector<int> key(static_cast<std::size_t>(r), -1), segLab(key), segLev(key);
    for (int v = 0; v < g.vertexCount; ++v) {
      const auto s = static_cast<std::size_t>(cur[static_cast<std::size_t>(v)]);
      if (key[s] >= 0) continue;
      key[s] = v;
      segLab[s] = lab[static_cast<std::size_t>(v)];
      segLev[s] = lev[static_cast<std::size_t>(v)];
    }
    const auto eligible = [&](int s) {
      const auto u = static_cast<std::size_t>(s);
      return area[u] <= h * clusterArea[static_cast<std::size_t>(segLab[u])] &&
             area[u] <= h * levelArea[static_cast<std::size_t>(segLev[u])];
    };
    const auto larger = [&](int a, int b) {
      const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
      return area[ua] != area[ub] ? area[ua] > area[ub] : key[ua] < key[ub];
    };
    // group[s]: the group of segment s; identity[group]: its largest member.
    std::vector<int> group(static_cast<std::size_t>(r)), identity(static_cast<std::size_t>(r));
    std::iota(group.begin(), group.end(), 0);
    std::iota(identity.begin(), identity.end(), 0);
    const auto root = [&](int s) {
      while (group[static_cast<std::size_t>(s)] != s) s = group[static_cast<std::size_t>(s)];
      return s;
    };
    const std::vector<std::pair<int, int>> adjacency = labelAdjacency(g, cur);
    const int rounds = maxRounds > 0 ? std::min(maxRounds, r) : r;
    for (int round = 0; round < rounds; ++round) {
      std::vector<int> best(static_cast<std::size_t>(r), -1);
      for (const auto& [s0, s1] : adjacency)
        for (const auto& [a, b] : {std::pair{root(s0), root(s1)}, std::pair{root(s1), root(s0)}}) {
          if (a == b) continue;
          const int ia = identity[static_cast<std::size_t>(a)], ib = identity[static_cast<std::size_t>(b)];
          if (!eligible(ia) || segLev[static_cast<std::size_t>(ia)] != segLev[static_cast<std::size_t>(ib)] ||
              segLab[static_cast<std::size_t>(ia)] == segLab[static_cast<std::size_t>(ib)] ||
              !(area[static_cast<std::size_t>(ib)] > area[static_cast<std::size_t>(ia)]))
            continue;
          int& c = best[static_cast<std::size_t>(a)];
          if (c < 0 || larger(ib, identity[static_cast<std::size_t>(c)])) c = b;
        }
      int merged = 0;
      for (int a = 0; a < r; ++a) {
        if (best[static_cast<std::size_t>(a)] < 0) continue;
        const int ra = root(a), rb = root(best[static_cast<std::size_t>(a)]);
        if (ra == rb) continue;
        const int ia = identity[static_cast<std::size_t>(ra)], ib = identity[static_cast<std::size_t>(rb)];
        group[static_cast<std::size_t>(ra)] = rb;
        identity[static_cast<std::size_t>(rb)] = larger(ia, ib) ? ia : ib;
        ++merged;
      }
      out.reductions += merged;
      if (merged == 0) break;
      ++out.rounds;
    }
    for (int& s : cur) s = root(s);
  }
  canonicalize(cur);
  out.segments = cur;
  return out;
}

// Both steps against the references on the given pose partitions, for several h and both
// round rules; returns the number of (h, rounds) cases with at least one reduction.
int expectSameAsReference(const MeshGraph& g, const std::vector<Partition>& poses,
                          const std::vector<double>& hs = {0.0, 0.01, 0.05, 0.1, 0.2, 0.5, 1.0}) {
  const OverSegmentation os = overSegmentLevels(g, poses);
  const std::vector<Partition> levels = referenceLevels(g, poses);
  EXPECT_EQ(os.levels.size(), levels.size());
  for (std::size_t i = 0; i < levels.size() && i < os.levels.size(); ++i)
    EXPECT_EQ(os.levels[i], levels[i]) << "level " << i;
  const CleaningContext ctx = prepareCleaning(g, poses, os, 2);
  int merging = 0;
  for (double h : hs)
    for (int rounds : {1, 0}) {
      const ReferenceResult ref = referenceClean(g, poses, levels, h, rounds);
      CleaningStats st;
      EXPECT_EQ(p2pClean(ctx, {h, 0, rounds}, &st), ref.segments) << "h " << h << " rounds " << rounds;
      EXPECT_EQ(st.reductions, ref.reductions) << "h " << h << " rounds " << rounds;
      EXPECT_EQ(st.rounds, ref.rounds) << "h " << h << " rounds " << rounds;
      EXPECT_EQ(p2pClean(ctx, {h, 7, rounds}), ref.segments) << "shuffled, h " << h << " rounds " << rounds;
      merging += ref.reductions > 0 ? 1 : 0;
    }
  return merging;
}

std::vector<Partition> clusteredPoses(const MeshAnimation& anim, const MeshGraph& g, int clusters) {
  PosePartitionOptions o;
  o.clusters = clusters;
  return partitionPoses(g, computeFeature(anim), o);
}

}  // namespace

TEST(SegReference, FlagPosePartitions) {
  const ProceduralAnimation flag = makeWavingFlag(24, 12, 16);
  const MeshGraph g = buildMeshGraph(flag.anim);
  EXPECT_GT(expectSameAsReference(g, clusteredPoses(flag.anim, g, 8)), 4);
}

TEST(SegReference, CylinderChainPosePartitions) {
  CylinderChainOptions co;
  co.poses = 20;
  const ProceduralAnimation chain = makeCylinderChain(5, co);
  const MeshGraph g = buildMeshGraph(chain.anim);
  EXPECT_GT(expectSameAsReference(g, clusteredPoses(chain.anim, g, 6)), 2);
}

// Random labels give many small scattered segments and many merges. The label ranges take
// every CAV row width of overSegmentLevels (8, 16 and 32 bits) and the cleaning's sparse-label
// path (labels far above the vertex count are relabelled).
TEST(SegReference, RandomPartitionsOfEveryLabelWidth) {
  const ProceduralAnimation flag = makeWavingFlag(20, 10, 2);
  const MeshGraph g = buildMeshGraph(flag.anim);
  std::mt19937 rng(17);
  for (const int scale : {1, 300, 70000, 100000000}) {
    for (const int poseCount : {1, 7, 13}) {
      std::vector<Partition> poses(static_cast<std::size_t>(poseCount),
                                   Partition(static_cast<std::size_t>(g.vertexCount)));
      for (std::size_t p = 0; p < poses.size(); ++p)
        for (std::size_t v = 0; v < poses[p].size(); ++v)
          // Mostly smooth bands (so segments are not all single vertices), some noise.
          poses[p][v] = scale * static_cast<int>(((v / (3 + p)) + (rng() % 7 == 0 ? rng() % 3 : 0)) % 4);
      SCOPED_TRACE("label scale " + std::to_string(scale) + ", poses " + std::to_string(poseCount));
      EXPECT_GT(expectSameAsReference(g, poses), 0);
    }
  }
}

TEST(SegReference, NoPosesAndNegativeLabels) {
  const ProceduralAnimation flag = makeWavingFlag(6, 3, 2);
  const MeshGraph g = buildMeshGraph(flag.anim);
  const OverSegmentation none = overSegmentLevels(g, {});
  ASSERT_EQ(none.levels.size(), 1u);
  EXPECT_EQ(none.segmentCount(), 1);
  Partition bad(static_cast<std::size_t>(g.vertexCount), 0);
  bad[5] = -3;
  EXPECT_THROW(overSegmentLevels(g, {bad}), strata::InputError);
  EXPECT_THROW(overSegmentLevels(g, {Partition(3, 0)}), strata::InputError);
}

// The case: horse-gallop, all 48 poses, the default clustering of `strata-anim
// segment` (hierarchical, 10 clusters, rotation feature).
TEST(DataSegReference, HorseGallopAllPoses) {
  const fs::path dir = fs::path(STRATA_TEST_DATA_DIR) / "anim" / "horse-gallop";
  if (!fs::exists(dir)) GTEST_SKIP() << "shared data absent: " << dir;
  const MeshAnimation anim = loadAnimation(dir.string());
  const MeshGraph g = buildMeshGraph(anim);
  const std::vector<Partition> poses = clusteredPoses(anim, g, 10);
  EXPECT_EQ(expectSameAsReference(g, poses, {0.01, 0.05, 0.1, 0.2}), 8);
}
