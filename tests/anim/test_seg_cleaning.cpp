// p2p-cleaning (Alg. 3.2, eq. 3.1-3.4): the reduction rule on hand-made cases, uniqueness
// under any reduction order (Lemma 3.1), resolution monotone in h.
#include <random>

#include <gtest/gtest.h>

#include "anim/clustering.h"
#include "anim/p2p_cleaning.h"
#include "anim/procedural.h"
#include "core/error.h"
#include "seg_test_util.h"

using namespace strata::anim;
using strata::anim::test::refines;
using strata::anim::test::relabel;

namespace {
// A strip of 21 vertex columns (two vertices each, one row of quads); partitions are given
// per column.
struct Strip {
  ProceduralAnimation flag = makeWavingFlag(20, 1, 1);
  MeshGraph g = buildMeshGraph(flag.anim);
  Partition byColumn(const std::vector<std::pair<int, int>>& ranges) const {  // (last column, label)
    Partition p(static_cast<std::size_t>(g.vertexCount), -1);
    for (int v = 0; v < g.vertexCount; ++v) {
      const int col = v % 21;
      for (const auto& [last, label] : ranges)
        if (col <= last) {
          p[static_cast<std::size_t>(v)] = label;
          break;
        }
    }
    return p;
  }
  Partition clean(const std::vector<Partition>& poses, double h, std::uint64_t seed = 0) const {
    const OverSegmentation os = overSegmentLevels(g, poses);
    const CleaningContext ctx = prepareCleaning(g, poses, os);
    return p2pClean(ctx, {h, seed});
  }
};
}  // namespace

TEST(SegCleaning, SmallSplitIsAbsorbedByItsLargerSibling) {
  Strip s;
  const std::vector<Partition> poses = {s.byColumn({{20, 0}}), s.byColumn({{9, 0}, {20, 1}}),
                                        s.byColumn({{10, 0}, {20, 1}})};
  // Over-segmentation: columns [0, 9], [10], [11, 20].
  EXPECT_EQ(labelCount(overSegment(s.g, poses)), 3);
  // h = 0.05: column 10 is larger than 5% of its pose-2 cluster (11 columns): kept.
  EXPECT_EQ(s.clean(poses, 0.05), canonical(overSegment(s.g, poses)));
  // h = 0.2: it is absorbed by [11, 20] (same cav up to pose 1, different at pose 2, larger),
  // not by [0, 9] (eq. 3.3: different cav at pose 1).
  EXPECT_EQ(s.clean(poses, 0.2), canonical(s.byColumn({{9, 0}, {20, 1}})));
}

TEST(SegCleaning, AbsorptionChainsAreResolvedTheSameWayInAnyOrder) {
  // Pose 1 cuts the strip into A = [0, 1] (label 0), B = [2, 4] (1), C = [5, 15] (0),
  // D = [16, 20] (1). With h = 0.5, A and B are small in their clusters: A points to B
  // (larger, other label) and B to C. Whatever order the reductions run in, both end in C.
  // (Alg. 3.2's sequential loop with live neighbourhoods would keep A apart if B went first:
  // the merged B+C then has C's label, A's.)
  Strip s;
  const std::vector<Partition> poses = {s.byColumn({{20, 0}}), s.byColumn({{1, 0}, {4, 1}, {15, 0}, {20, 1}})};
  const Partition expected = canonical(s.byColumn({{15, 0}, {20, 1}}));
  EXPECT_EQ(s.clean(poses, 0.5), expected);
  for (std::uint64_t seed = 1; seed <= 50; ++seed) EXPECT_EQ(s.clean(poses, 0.5, seed), expected) << seed;
}

TEST(SegCleaning, EqualAreasDoNotAbsorbEachOther) {  // eq. 3.4 is strict
  Strip s;
  // Columns 0..9 and 11..20 mirror each other; column 10 is split off at pose 1 into two
  // halves of equal area? Use two equal mid pieces [8, 9] and [10, 11] between big ends.
  const std::vector<Partition> poses = {s.byColumn({{20, 0}}), s.byColumn({{7, 0}, {9, 1}, {11, 2}, {20, 3}})};
  const Partition out = s.clean(poses, 0.3);
  // [8, 9] and [10, 11] have equal areas and are whole clusters: neither may go.
  EXPECT_EQ(out, canonical(poses[1]));
}

TEST(SegCleaning, ResultIsIndependentOfReductionOrderAndClusterIds) {  // Lemma 3.1
  for (const ProceduralAnimation& a : {makeWavingFlag(24, 12, 12), makeCylinderChain(4)}) {
    SCOPED_TRACE(a.anim.name);
    const MeshGraph g = buildMeshGraph(a.anim);
    PosePartitionOptions po;
    po.clusters = 7;
    const std::vector<Partition> poses = partitionPoses(g, computeFeature(a.anim), po);
    const OverSegmentation os = overSegmentLevels(g, poses);
    const CleaningContext ctx = prepareCleaning(g, poses, os);
    std::mt19937 rng(11);
    for (double h : {0.01, 0.05, 0.2, 0.6})
      for (int rounds : {1, 0}) {  // one round per pose (default) and rounds until none applies
        CleaningStats st;
        const Partition reference = p2pClean(ctx, {h, 0, rounds}, &st);
        EXPECT_EQ(os.segmentCount() - labelCount(reference), st.reductions);
        for (std::uint64_t seed = 1; seed <= 12; ++seed)
          EXPECT_EQ(p2pClean(ctx, {h, seed, rounds}), reference) << h << " " << seed << " " << rounds;
        // Other cluster ids for the same partitions: same result.
        std::vector<Partition> renamed = poses;
        for (Partition& p : renamed) p = relabel(p, rng);
        const OverSegmentation os2 = overSegmentLevels(g, renamed);
        EXPECT_EQ(p2pClean(prepareCleaning(g, renamed, os2), {h, 99, rounds}), reference);
      }
  }
}

TEST(SegCleaning, ResolutionFallsWithH) {
  // On a doubling grid of h the segment count never increases; on a fine grid it may
  // (rarely, by a few segments: see p2p_cleaning.h), which is counted and bounded here.
  // (With rounds until none applies, maxRounds = 0, real data breaks even the doubling
  // grid: samba, 10 clusters, h = 0.0005 -> 1893 segments but h = 0.001 -> 2679.)
  for (const ProceduralAnimation& a : {makeWavingFlag(30, 15, 16), makeCylinderChain(6)}) {
    SCOPED_TRACE(a.anim.name);
    const MeshGraph g = buildMeshGraph(a.anim);
    for (PartitionMethod m : {PartitionMethod::Hierarchical, PartitionMethod::RegionGrowing}) {
      PosePartitionOptions po;
      po.method = m;
      po.clusters = 8;
      const std::vector<Partition> poses = partitionPoses(g, computeFeature(a.anim), po);
      const OverSegmentation os = overSegmentLevels(g, poses);
      const CleaningContext ctx = prepareCleaning(g, poses, os);
      EXPECT_EQ(p2pClean(ctx, {0.0, 0}), canonical(os.segments()));
      int previous = os.segmentCount();
      for (double h : {0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0}) {
        const Partition c = p2pClean(ctx, {h, 0});
        EXPECT_LE(labelCount(c), previous) << "h = " << h;
        EXPECT_TRUE(labelsConnected(g, c));
        EXPECT_TRUE(refines(os.segments(), c));
        previous = labelCount(c);
      }
      EXPECT_LE(previous, 4);  // h = 1: every segment is eligible; one round per pose leaves a few
      int increases = 0, worst = 0;
      previous = os.segmentCount();
      for (int i = 1; i <= 40; ++i) {
        const int n = labelCount(p2pClean(ctx, {i / 40.0, 0}));
        if (n > previous) ++increases, worst = std::max(worst, n - previous);
        previous = n;
      }
      EXPECT_LE(increases, 4);
      std::printf("[%s, %s] fine grid: %d increases, largest +%d\n", a.anim.name.c_str(), partitionMethodName(m),
                  increases, worst);
    }
  }
}

TEST(SegCleaning, RejectsBadParameters) {
  Strip s;
  const std::vector<Partition> poses = {s.byColumn({{20, 0}})};
  const OverSegmentation os = overSegmentLevels(s.g, poses);
  const CleaningContext ctx = prepareCleaning(s.g, poses, os);
  EXPECT_THROW(p2pClean(ctx, {-0.1, 0}), strata::InputError);
  EXPECT_THROW(p2pClean(ctx, {std::nan(""), 0}), strata::InputError);
  EXPECT_THROW(p2pClean(CleaningContext{}, {0.1, 0}), strata::InputError);
  EXPECT_THROW(prepareCleaning(s.g, {}, os), strata::InputError);
}
