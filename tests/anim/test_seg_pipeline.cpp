// The pipeline end to end on the procedural animations: the chain's known bones are
// recovered; the deformable ones give connected, finite, monotone results.
#include <gtest/gtest.h>

#include "anim/procedural.h"
#include "anim/segmentation.h"
#include "core/error.h"
#include "seg_test_util.h"

using namespace strata::anim;
using strata::anim::test::purity;
using strata::anim::test::refines;

TEST(SegPipeline, CylinderChainBonesRecoveredByBothPartitionings) {
  for (PartitionMethod m : {PartitionMethod::Hierarchical, PartitionMethod::RegionGrowing}) {
    SCOPED_TRACE(partitionMethodName(m));
    const ProceduralAnimation c = makeCylinderChain(5);
    const MeshGraph g = buildMeshGraph(c.anim);
    SegmentationOptions o;
    o.partition.method = m;
    o.partition.clusters = 5;
    o.h = {0.0, 0.2};
    const SegmentationResult r = segmentAnimation(c.anim, g, o);
    // Without cleaning the over-segmentation is finer than the bones (joint rings flicker
    // between neighbouring clusters), and exact up to those rings.
    EXPECT_GT(r.overSegmentation.segmentCount(), 5);
    EXPECT_GT(purity(r.overSegmentation.segments(), c.vertexBone), 0.99);
    EXPECT_EQ(r.resolutions[0].segments, canonical(r.overSegmentation.segments()));  // h = 0 removes nothing
    // Cleaning removes them: one segment per bone, misassigned vertices only on joint rings.
    const Partition& s = r.resolutions[1].segments;
    EXPECT_EQ(labelCount(s), 5);
    EXPECT_GT(purity(s, c.vertexBone), 0.98);
    EXPECT_TRUE(labelsConnected(g, s));
    EXPECT_TRUE(refines(r.overSegmentation.segments(), s));
  }
}

TEST(SegPipeline, ChainWithMoreClustersThanBones) {
  // 8 clusters per pose on 4 bones: the extra clusters are bands around the joints. A band
  // that is a whole cluster of its pose is not "small within its cluster" (eq. 3.1), so it
  // survives small h; larger h removes it (and h = 1 leaves less than the bones).
  const ProceduralAnimation c = makeCylinderChain(4);
  const MeshGraph g = buildMeshGraph(c.anim);
  SegmentationOptions o;
  o.partition.clusters = 8;
  o.h = {0.3, 0.6, 1.0};
  const SegmentationResult r = segmentAnimation(c.anim, g, o);
  EXPECT_LT(labelCount(r.resolutions[0].segments), r.overSegmentation.segmentCount());
  EXPECT_LE(labelCount(r.resolutions[1].segments), 8);
  EXPECT_GT(purity(r.resolutions[1].segments, c.vertexBone), 0.95);
  EXPECT_LT(labelCount(r.resolutions[2].segments), 4);
}

TEST(SegPipeline, DeformableAnimationsGiveConnectedMonotoneResolutions) {
  for (const ProceduralAnimation& a : {makeWavingFlag(20, 10, 10), makeBendingBar(30, 6)}) {
    SCOPED_TRACE(a.anim.name);
    const MeshGraph g = buildMeshGraph(a.anim);
    SegmentationOptions o;
    o.partition.clusters = 6;
    o.h = {0.0, 0.01, 0.05, 0.1, 0.2, 0.5, 1.0};
    const SegmentationResult r = segmentAnimation(a.anim, g, o);
    for (const auto& f : r.feature) EXPECT_TRUE(f.allFinite());
    for (const auto& p : r.posePartitions) {
      EXPECT_TRUE(labelsConnected(g, p));
      EXPECT_LE(labelCount(p), 6);
    }
    int previous = r.overSegmentation.segmentCount();
    for (const auto& res : r.resolutions) {
      EXPECT_TRUE(labelsConnected(g, res.segments));
      EXPECT_TRUE(refines(r.overSegmentation.segments(), res.segments));
      EXPECT_LE(labelCount(res.segments), previous) << "h = " << res.h;
      previous = labelCount(res.segments);
      EXPECT_EQ(res.colours.colour.size(), static_cast<std::size_t>(labelCount(res.segments)));
    }
    EXPECT_EQ(r.variable.size(), r.posePartitions.size());
    EXPECT_EQ(labelCount(r.baselineKMeans), 6);
    EXPECT_TRUE(labelsConnected(g, r.baselineGrowing));
  }
}

TEST(SegPipeline, StreamedReplayEndsWithTheOfflineResult) {  // 3.2.2
  const ProceduralAnimation c = makeCylinderChain(4);
  const MeshGraph g = buildMeshGraph(c.anim);
  SegmentationOptions o;
  o.partition.clusters = 4;
  o.h = {0.2};
  o.realtime = true;
  const SegmentationResult r = segmentAnimation(c.anim, g, o);
  EXPECT_EQ(r.realtimeFinal, r.resolutions[0].segments);
  EXPECT_GT(r.timings.realtime, 0.0);
}

TEST(SegPipeline, RejectsBadOptions) {
  const ProceduralAnimation c = makeCylinderChain(2);
  const MeshGraph g = buildMeshGraph(c.anim);
  SegmentationOptions o;
  o.h = {1.5};
  EXPECT_THROW(segmentAnimation(c.anim, g, o), strata::InputError);
  o.h = {0.1};
  o.partition.clusters = 0;
  EXPECT_THROW(segmentAnimation(c.anim, g, o), strata::InputError);
  o.partition.clusters = 2;
  const MeshGraph other = buildMeshGraph(makeCylinderChain(3).anim);
  EXPECT_THROW(segmentAnimation(c.anim, other, o), strata::InputError);
}
