// Per-pose partitioning: connected clusters, cluster counts, known answers, parallel runs.
#include <random>

#include <gtest/gtest.h>

#include "anim/clustering.h"
#include "anim/procedural.h"
#include "core/error.h"
#include "seg_test_util.h"

using namespace strata::anim;

namespace {
// A flag grid whose feature is a step: 0 left of x = 1.5, 1 right of it, plus noise.
struct StepCase {
  ProceduralAnimation flag = makeWavingFlag(20, 10, 1);
  MeshGraph g = buildMeshGraph(flag.anim);
  Eigen::VectorXd f;
  std::vector<int> truth;
  StepCase() {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> noise(-0.05, 0.05);
    f.resize(g.vertexCount);
    for (int v = 0; v < g.vertexCount; ++v) {
      const bool right = flag.anim.rest(0, v) > 1.5;
      truth.push_back(right);
      f[v] = (right ? 1.0 : 0.0) + noise(rng);
    }
  }
};
}  // namespace

TEST(SegClustering, StepFeatureIsSplitExactly) {
  StepCase s;
  const Partition h = hierarchicalClustering(s.g, s.f, 2);
  const Partition r = regionGrowing(s.g, s.f, 2);
  const Partition k = kMeans1D(s.f, 2);
  for (const Partition* p : {&h, &r, &k}) {
    EXPECT_EQ(labelCount(*p), 2);
    EXPECT_EQ(strata::anim::test::purity(*p, s.truth), 1.0);
  }
}

TEST(SegClustering, ClustersAreConnectedAndAtMostK) {
  const ProceduralAnimation flag = makeWavingFlag(24, 12, 6);
  const MeshGraph g = buildMeshGraph(flag.anim);
  const FeatureSequence f = computeFeature(flag.anim);
  for (int k : {1, 3, 7, 15}) {
    for (const auto& x : f) {
      const Partition h = hierarchicalClustering(g, x, k);
      const Partition r = regionGrowing(g, x, k);
      EXPECT_TRUE(labelsConnected(g, h));
      EXPECT_TRUE(labelsConnected(g, r));
      EXPECT_LE(labelCount(h), k);
      EXPECT_LE(labelCount(r), k);
      EXPECT_EQ(h, canonical(h));
    }
  }
}

TEST(SegClustering, HierarchicalReachesKOnAVaryingFeature) {
  const ProceduralAnimation flag = makeWavingFlag(24, 12, 1);
  const MeshGraph g = buildMeshGraph(flag.anim);
  Eigen::VectorXd x = flag.anim.rest.row(0).transpose();  // strictly varying along x
  EXPECT_EQ(labelCount(hierarchicalClustering(g, x, 9)), 9);
}

TEST(SegClustering, ConstantFeatureGivesOneClusterPerComponent) {
  // Two disjoint chains in one mesh: two components, constant feature.
  const ProceduralAnimation a = makeCylinderChain(2), b = makeCylinderChain(2);
  MeshAnimation m = a.anim;
  const int V = a.anim.vertexCount();
  m.rest.conservativeResize(3, 2 * V);
  m.rest.rightCols(V) = b.anim.rest.colwise() + Eigen::Vector3d(0, 5, 0);
  m.faces.conservativeResize(3, 2 * a.anim.faceCount());
  m.faces.rightCols(a.anim.faceCount()) = b.anim.faces.array() + V;
  const MeshGraph g = buildMeshGraph(m);
  const Eigen::VectorXd x = Eigen::VectorXd::Constant(2 * V, 0.3);
  const Partition h = hierarchicalClustering(g, x, 5);
  const Partition r = regionGrowing(g, x, 1);
  EXPECT_EQ(labelCount(h), 2);
  EXPECT_EQ(labelCount(r), 2);  // a seed added for the unseeded component
  EXPECT_TRUE(labelsConnected(g, h));
  EXPECT_TRUE(labelsConnected(g, r));
}

TEST(SegClustering, ParallelOverPosesEqualsSerial) {
  const ProceduralAnimation flag = makeWavingFlag(16, 8, 9);
  const MeshGraph g = buildMeshGraph(flag.anim);
  const FeatureSequence f = computeFeature(flag.anim);
  for (PartitionMethod m : {PartitionMethod::Hierarchical, PartitionMethod::RegionGrowing}) {
    PosePartitionOptions o;
    o.method = m;
    o.clusters = 5;
    o.threads = 1;
    const auto serial = partitionPoses(g, f, o);
    o.threads = 4;
    int calls = 0;
    o.progress = [&](int done, int total) {
      ++calls;
      EXPECT_LE(done, total);
    };
    const auto parallel = partitionPoses(g, f, o);
    EXPECT_EQ(serial, parallel);
    EXPECT_EQ(calls, 9);
  }
}

TEST(SegClustering, SeededRegionGrowingStaysInMask) {
  StepCase s;
  std::vector<char> mask(static_cast<std::size_t>(s.g.vertexCount), 0);
  for (int v = 0; v < s.g.vertexCount; ++v)
    mask[static_cast<std::size_t>(v)] = s.truth[static_cast<std::size_t>(v)] ? 1 : 0;
  int seed = 0;
  while (!mask[static_cast<std::size_t>(seed)]) ++seed;
  const Partition p = seededRegionGrowing(s.g, s.f, {seed}, {1.0}, mask);
  for (int v = 0; v < s.g.vertexCount; ++v)
    EXPECT_EQ(p[static_cast<std::size_t>(v)], mask[static_cast<std::size_t>(v)] ? 0 : -1);
  EXPECT_THROW(seededRegionGrowing(s.g, s.f, {0}, {1.0}, mask), strata::InputError);  // seed outside the mask
}

TEST(SegClustering, RejectsMalformedInput) {
  StepCase s;
  Eigen::VectorXd bad = s.f;
  bad[3] = std::nan("");
  EXPECT_THROW(hierarchicalClustering(s.g, bad, 3), strata::InputError);
  EXPECT_THROW(regionGrowing(s.g, bad, 3), strata::InputError);
  EXPECT_THROW(kMeans1D(bad, 3), strata::InputError);
  EXPECT_THROW(hierarchicalClustering(s.g, s.f.head(10), 3), strata::InputError);
  EXPECT_THROW(regionGrowing(s.g, s.f, 0), strata::InputError);
  EXPECT_THROW(parsePartitionMethod("spectral"), strata::InputError);
}
