// Colour propagation (3.2.1).
#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "anim/clustering.h"
#include "anim/colour_propagation.h"
#include "anim/oversegmentation.h"
#include "anim/procedural.h"
#include "core/error.h"

using namespace strata::anim;

namespace {
std::tuple<float, float, float> key(const Rgb& c) { return {c.r, c.g, c.b}; }
}  // namespace

TEST(SegColours, WheelHasTwelveDistinctHuesAndRingsBeyond) {
  std::set<std::tuple<float, float, float>> seen;
  for (const Rgb& c : hueWheel()) seen.insert(key(c));
  EXPECT_EQ(seen.size(), 12u);
  EXPECT_EQ(hueWheel()[0], (Rgb{1, 1, 0}));  // yellow first, as in Fig. 3.5
  EXPECT_EQ(hueWheel()[3], (Rgb{0, 0, 1}));  // blue (3)
  for (int i = 12; i < 72; ++i) seen.insert(key(paletteColour(i)));
  EXPECT_EQ(seen.size(), 72u);
}

TEST(SegColours, FirstColouringHasNoNeighbourConflicts) {
  const ProceduralAnimation flag = makeWavingFlag(24, 12, 6);
  const MeshGraph g = buildMeshGraph(flag.anim);
  const FeatureSequence f = computeFeature(flag.anim);
  for (int k : {3, 8, 20}) {
    const Partition p = hierarchicalClustering(g, f[2], k);
    const SegmentColours c = colourFirst(g, p);
    ASSERT_EQ(c.colour.size(), static_cast<std::size_t>(labelCount(p)));
    EXPECT_TRUE(coloursConflictFree(g, p, c));
    const SegmentColours c2 = colourFirst(g, p, 2);  // 2-ring: still conflict free
    EXPECT_TRUE(coloursConflictFree(g, p, c2));
  }
}

TEST(SegColours, MoreThanTwelveNeighboursUseTheOuterRings) {
  // A strip whose bottom row has one label per vertex (18) and whose top row is one label
  // adjacent to all of them: with the 2-ring every label conflicts with every other.
  const ProceduralAnimation flag = makeWavingFlag(17, 1, 1);
  const MeshGraph g = buildMeshGraph(flag.anim);
  Partition p(static_cast<std::size_t>(g.vertexCount));
  for (int v = 0; v < g.vertexCount; ++v)
    p[static_cast<std::size_t>(v)] = v < 18 ? v : 18;  // bottom row: one label each
  const SegmentColours c = colourFirst(g, p, 2);
  EXPECT_TRUE(coloursConflictFree(g, p, c));
  std::set<std::tuple<float, float, float>> used;
  for (const Rgb& x : c.colour) used.insert(key(x));
  EXPECT_EQ(used.size(), 19u);  // all 19 labels are within two rings of each other: 19 colours, 7 from the outer ring
}

TEST(SegColours, PropagationKeepsColoursOfUnchangedAndSplitClusters) {
  const ProceduralAnimation flag = makeWavingFlag(20, 10, 1);
  const MeshGraph g = buildMeshGraph(flag.anim);
  Partition past(static_cast<std::size_t>(g.vertexCount)), future(past.size());
  for (int v = 0; v < g.vertexCount; ++v) {
    const double x = flag.anim.rest(0, v);
    past[static_cast<std::size_t>(v)] = x < 1.0 ? 0 : (x < 2.0 ? 1 : 2);
    // Future: label 1 is split into a large part (x < 1.8) and a small one.
    future[static_cast<std::size_t>(v)] = x < 1.0 ? 0 : (x < 1.8 ? 1 : (x < 2.0 ? 3 : 2));
  }
  canonicalize(future);
  const SegmentColours pc = colourFirst(g, past);
  // Same partition: same colours.
  EXPECT_EQ(propagateColours(g, past, pc, past).colour, pc.colour);
  const SegmentColours fc = propagateColours(g, past, pc, future);
  EXPECT_TRUE(coloursConflictFree(g, future, fc));
  const auto colourAt = [&](const Partition& p, const SegmentColours& c, double x) {
    for (int v = 0; v < g.vertexCount; ++v)
      if (std::abs(flag.anim.rest(0, v) - x) < 1e-9)
        return c.colour[static_cast<std::size_t>(p[static_cast<std::size_t>(v)])];
    return Rgb{};
  };
  EXPECT_EQ(colourAt(future, fc, 0.0), colourAt(past, pc, 0.0));
  EXPECT_EQ(colourAt(future, fc, 1.5), colourAt(past, pc, 1.5));  // the larger part of the split inherits
  EXPECT_EQ(colourAt(future, fc, 3.0), colourAt(past, pc, 3.0));
  EXPECT_FALSE(colourAt(future, fc, 1.95) == colourAt(past, pc, 1.5));  // the small part does not
}

TEST(SegColours, SequenceOverPosePartitionsIsConflictFreeAndStable) {
  const ProceduralAnimation flag = makeWavingFlag(24, 12, 10);
  const MeshGraph g = buildMeshGraph(flag.anim);
  PosePartitionOptions o;
  o.clusters = 6;
  const auto poses = partitionPoses(g, computeFeature(flag.anim), o);
  const auto colours = colourSequence(g, poses);
  ASSERT_EQ(colours.size(), poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_TRUE(coloursConflictFree(g, poses[i], colours[i]));
    for (const Rgb& c : colours[i].colour) {
      EXPECT_GE(std::min({c.r, c.g, c.b}), 0.0f);
      EXPECT_LE(std::max({c.r, c.g, c.b}), 1.0f);
    }
  }
  // Inheritance: most of the area keeps its colour from one pose to the next.
  double kept = 0, total = 0;
  for (std::size_t i = 1; i < poses.size(); ++i)
    for (int v = 0; v < g.vertexCount; ++v) {
      total += g.vertexArea[v];
      if (colours[i].colour[static_cast<std::size_t>(poses[i][static_cast<std::size_t>(v)])] ==
          colours[i - 1].colour[static_cast<std::size_t>(poses[i - 1][static_cast<std::size_t>(v)])])
        kept += g.vertexArea[v];
    }
  EXPECT_GT(kept / total, 0.5);
}

TEST(SegColours, RejectsMismatchedInput) {
  const ProceduralAnimation flag = makeWavingFlag(4, 2, 1);
  const MeshGraph g = buildMeshGraph(flag.anim);
  const Partition p(static_cast<std::size_t>(g.vertexCount), 0);
  EXPECT_THROW(propagateColours(g, p, SegmentColours{}, p), strata::InputError);
  EXPECT_THROW(propagateColours(g, Partition(2, 0), colourFirst(g, p), p), strata::InputError);
}
