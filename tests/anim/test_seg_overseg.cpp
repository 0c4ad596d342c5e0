// Over-segmentation (Def. 3.1-3.3, Alg. 3.1) and the joins of 3.2.2-3.2.6: the result
// must not depend on the order in which partitionings are joined.
#include <numeric>
#include <random>

#include <gtest/gtest.h>

#include "anim/clustering.h"
#include "anim/oversegmentation.h"
#include "anim/procedural.h"
#include "core/error.h"
#include "seg_test_util.h"

using namespace strata::anim;
using strata::anim::test::refines;
using strata::anim::test::relabel;

namespace {
struct Fixture {
  ProceduralAnimation flag = makeWavingFlag(20, 10, 10);
  MeshGraph g = buildMeshGraph(flag.anim);
  std::vector<Partition> poses;
  Fixture() {
    PosePartitionOptions o;
    o.clusters = 6;
    poses = partitionPoses(g, computeFeature(flag.anim), o);
  }
};
}  // namespace

TEST(SegOverSeg, SegmentsAreMaximalConnectedEqualCavSets) {
  Fixture f;
  const Partition os = overSegment(f.g, f.poses);
  EXPECT_TRUE(labelsConnected(f.g, os));
  for (const auto& [u, v] : f.g.edges) {
    bool sameCav = true;
    for (const Partition& p : f.poses)
      sameCav = sameCav && p[static_cast<std::size_t>(u)] == p[static_cast<std::size_t>(v)];
    // Def. 3.2: an edge with equal CAV joins one segment; an edge between segments has different CAVs.
    EXPECT_EQ(sameCav, os[static_cast<std::size_t>(u)] == os[static_cast<std::size_t>(v)]);
  }
  for (const Partition& p : f.poses) EXPECT_TRUE(refines(os, p));
}

TEST(SegOverSeg, LevelsRefineEachOther) {  // Property 3.1
  Fixture f;
  const OverSegmentation os = overSegmentLevels(f.g, f.poses);
  ASSERT_EQ(os.levels.size(), f.poses.size() + 1);
  EXPECT_EQ(labelCount(os.levels[0]), 1);  // the flag is one component
  for (std::size_t i = 1; i < os.levels.size(); ++i) {
    EXPECT_TRUE(refines(os.levels[i], os.levels[i - 1]));
    EXPECT_EQ(canonical(os.levels[i]),
              canonical(overSegment(f.g, {f.poses.begin(), f.poses.begin() + static_cast<long>(i)})));
  }
}

// overSegmentLevels filters live edges and labels components by union-find (issue 17); its
// labels must be exactly the BFS's (equalLabelComponents numbers segments by their first
// vertex), not just the same partition, since segment ids are written out and compared.
TEST(SegOverSeg, LevelsHaveExactlyTheBfsLabelsOnRandomPartitions) {
  Fixture f;
  std::mt19937 rng(11);
  std::vector<Partition> poses(12, Partition(static_cast<std::size_t>(f.g.vertexCount)));
  for (Partition& p : poses)
    for (int& l : p) l = static_cast<int>(rng() % 3u);  // many small, scattered segments
  const OverSegmentation os = overSegmentLevels(f.g, poses);
  ASSERT_EQ(os.levels.size(), poses.size() + 1);
  EXPECT_GT(os.segmentCount(), 50);
  Partition zero(static_cast<std::size_t>(f.g.vertexCount), 0);
  EXPECT_EQ(os.levels[0], equalLabelComponents(f.g, {&zero}));
  for (std::size_t i = 1; i < os.levels.size(); ++i) {
    std::vector<const Partition*> prefix;
    for (std::size_t j = 0; j < i; ++j) prefix.push_back(&poses[j]);
    EXPECT_EQ(os.levels[i], equalLabelComponents(f.g, prefix)) << "level " << i;
  }
}

TEST(SegOverSeg, JoinOrderDoesNotMatter) {
  Fixture f;
  const Partition reference = canonical(overSegment(f.g, f.poses));
  std::mt19937 rng(42);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Partition> shuffled = f.poses;
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    for (Partition& p : shuffled) p = relabel(p, rng);  // cluster ids mean nothing
    EXPECT_EQ(canonical(overSegment(f.g, shuffled)), reference);
    // Real-time (3.2.2): one pose at a time, in this order.
    RealtimeSegmenter rt(f.g);
    for (const Partition& p : shuffled) rt.addPose(p);
    EXPECT_EQ(canonical(rt.current()), reference);
    // A random binary tree of joins.
    std::vector<Partition> pool = shuffled;
    for (int guard = 0; pool.size() > 1 && guard < 1000; ++guard) {
      std::uniform_int_distribution<std::size_t> pick(0, pool.size() - 1);
      const std::size_t a = pick(rng);
      std::size_t b = pick(rng);
      if (a == b) continue;
      pool[a] = join(f.g, pool[a], pool[b]);
      pool.erase(pool.begin() + static_cast<long>(b));
    }
    EXPECT_EQ(canonical(pool.front()), reference);
  }
}

TEST(SegOverSeg, VariableSegmentationJoinsNeighbouringPoses) {
  Fixture f;
  const auto var = variableSegmentation(f.g, f.poses);
  ASSERT_EQ(var.size(), f.poses.size());
  for (std::size_t t = 0; t + 1 < var.size(); ++t) {
    EXPECT_TRUE(refines(var[t], f.poses[t]));
    EXPECT_TRUE(refines(var[t], f.poses[t + 1]));
    EXPECT_EQ(canonical(var[t]), canonical(overSegment(f.g, {f.poses[t], f.poses[t + 1]})));
  }
  EXPECT_EQ(canonical(var.back()), canonical(f.poses.back()));
}

TEST(SegOverSeg, CombineThroughABijectiveVertexMap) {
  Fixture f;
  // Animation B is A with its vertices renumbered; its segmentation travels through the map.
  const int V = f.g.vertexCount;
  std::vector<int> bToA(static_cast<std::size_t>(V));
  std::iota(bToA.begin(), bToA.end(), 0);
  std::mt19937 rng(3);
  std::shuffle(bToA.begin(), bToA.end(), rng);
  const Partition segA = overSegment(f.g, {f.poses.begin(), f.poses.begin() + 5});
  const Partition segBinA = overSegment(f.g, {f.poses.begin() + 5, f.poses.end()});
  Partition segB(static_cast<std::size_t>(V));
  for (int v = 0; v < V; ++v)
    segB[static_cast<std::size_t>(v)] = segBinA[static_cast<std::size_t>(bToA[static_cast<std::size_t>(v)])];
  EXPECT_EQ(canonical(combineSegmentations(f.g, segA, segB, bToA)), canonical(overSegment(f.g, f.poses)));
  std::vector<int> notBijective = bToA;
  notBijective[0] = notBijective[1];
  EXPECT_THROW(combineSegmentations(f.g, segA, segB, notBijective), strata::InputError);
  EXPECT_THROW(combineSegmentations(f.g, segA, segB, std::vector<int>(5, 0)), strata::InputError);
}

TEST(SegOverSeg, CombineVelocityAndAccelerationSegmentations) {  // 3.2.5, Fig. 3.7 (top)
  Fixture f;
  const Eigen::VectorXd vel = meanFeature(computeFeature(f.flag.anim, {FeatureKind::Velocity}));
  const Eigen::VectorXd acc = meanFeature(computeFeature(f.flag.anim, {FeatureKind::Acceleration}));
  const Partition sv = regionGrowing(f.g, vel, 4), sa = regionGrowing(f.g, acc, 4);
  std::vector<int> identity(static_cast<std::size_t>(f.g.vertexCount));
  std::iota(identity.begin(), identity.end(), 0);
  const Partition both = combineSegmentations(f.g, sv, sa, identity);
  EXPECT_TRUE(refines(both, sv));
  EXPECT_TRUE(refines(both, sa));
  EXPECT_TRUE(labelsConnected(f.g, both));
  EXPECT_GE(labelCount(both), std::max(labelCount(sv), labelCount(sa)));
  EXPECT_EQ(canonical(both), canonical(combineSegmentations(f.g, sa, sv, identity)));  // either order
}

TEST(SegOverSeg, EditingJoinsOnlyTheEditedPose) {  // 3.2.6
  Fixture f;
  const Partition final = overSegment(f.g, f.poses);
  // An "edited" pose: pose 3's partition with its cluster 0 split along x = 1.
  Partition edited = f.poses[3];
  for (int v = 0; v < f.g.vertexCount; ++v)
    if (f.flag.anim.rest(0, v) < 1.0) edited[static_cast<std::size_t>(v)] += 100;
  std::vector<Partition> all = f.poses;
  all.push_back(edited);
  EXPECT_EQ(canonical(editSegmentation(f.g, final, edited)), canonical(overSegment(f.g, all)));
}

TEST(SegOverSeg, CanonicalLabelsFromSparseIds) {
  Partition p = {2000000000, 7, 2000000000, 7, 3};
  EXPECT_EQ(canonicalize(p), 3);
  EXPECT_EQ(p, (Partition{0, 1, 0, 1, 2}));
  Partition bad = {0, -1};
  EXPECT_THROW(canonicalize(bad), strata::InputError);
}

TEST(SegOverSeg, RejectsMismatchedPartitions) {
  Fixture f;
  EXPECT_THROW(overSegment(f.g, {Partition(3, 0)}), strata::InputError);
  EXPECT_THROW(join(f.g, f.poses[0], Partition(3, 0)), strata::InputError);
  Partition negative = f.poses[0];
  negative[0] = -2;
  EXPECT_THROW(overSegmentLevels(f.g, {negative}), strata::InputError);
  RealtimeSegmenter rt(f.g);
  EXPECT_THROW(rt.addPose(Partition(1, 0)), strata::InputError);
}
