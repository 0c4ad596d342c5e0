// Segment boundary clean-up (issue 16): connected segments, borders that follow the motion,
// border length per area that does not rise; on procedural and real data.
#include <cstdio>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "anim/boundary_cleanup.h"
#include "anim/mesh_animation.h"
#include "anim/procedural.h"
#include "anim/segmentation.h"
#include "core/error.h"

namespace fs = std::filesystem;
using namespace strata::anim;

TEST(SegBoundary, BorderLengthOfAKnownCut) {
  // A unit square of 2 x 1 cells (3 x 2 grid vertices), split by label at x < 1 / x >= 1:
  // the border runs through the faces touching both columns.
  MeshAnimation a;
  a.rest.resize(3, 6);
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 3; ++i) a.rest.col(j * 3 + i) = Eigen::Vector3d(i, j, 0);
  a.faces.resize(3, 4);
  a.faces.col(0) << 0, 1, 4;
  a.faces.col(1) << 0, 4, 3;
  a.faces.col(2) << 1, 2, 5;
  a.faces.col(3) << 1, 5, 4;
  EXPECT_EQ(measureBorders(a.faces, a.rest, {0, 0, 0, 0, 0, 0}).length, 0.0);
  // Labels: column 0 -> 0, columns 1, 2 -> 1. Faces 0 (0,1,4) and 1 (0,4,3) are cut:
  // face 0 uncut edge 1-4 (length 1) -> 0.5; face 1 uncut edge 4-3 (length 1) -> 0.5.
  const BorderMeasure m = measureBorders(a.faces, a.rest, {0, 1, 1, 0, 1, 1});
  EXPECT_NEAR(m.length, 1.0, 1e-12);
  EXPECT_NEAR(m.area, 2.0, 1e-12);
  EXPECT_NEAR(m.perArea(), 1.0, 1e-12);
  EXPECT_EQ(m.segments, 2);
}

TEST(SegBoundary, DisconnectedPiecesAndSmallSegmentsAreAbsorbed) {
  const ProceduralAnimation p = makeCylinderChain(3);
  const MeshGraph g = buildMeshGraph(p.anim);
  Partition noisy = p.vertexBone;
  // An island of bone 2's label inside bone 0, and a one-vertex segment inside bone 1.
  int island = -1, lone = -1;
  for (int v = 0; v < p.anim.vertexCount(); ++v) {
    const double x = p.anim.rest(0, v);
    if (island < 0 && std::abs(x - 0.5) < 0.1) island = v;
    if (lone < 0 && std::abs(x - 1.5) < 0.1) lone = v;
  }
  ASSERT_GE(island, 0);
  ASSERT_GE(lone, 0);
  noisy[static_cast<std::size_t>(island)] = 2;
  noisy[static_cast<std::size_t>(lone)] = 3;
  EXPECT_FALSE(labelsConnected(g, noisy));
  int absorbed = 0;
  const Partition fixed = makeSegmentsConnected(g, noisy, 4, &absorbed);
  EXPECT_TRUE(labelsConnected(g, fixed));
  EXPECT_EQ(absorbed, 2);
  EXPECT_EQ(labelCount(fixed), 3);
  EXPECT_EQ(canonical(fixed), canonical(p.vertexBone));
}

TEST(SegBoundary, NoisyBordersOfARigidChainFollowTheMotion) {
  const ProceduralAnimation p = makeCylinderChain(4);
  const MeshGraph g = buildMeshGraph(p.anim);
  // Flip 40 % of the vertices within 0.25 of a joint to the bone across the joint, and
  // plant islands: the ragged, noisy borders of a per-pose clustering.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  Partition noisy = p.vertexBone;
  for (int v = 0; v < p.anim.vertexCount(); ++v) {
    const double x = p.anim.rest(0, v);
    const int b = p.vertexBone[static_cast<std::size_t>(v)];
    const double toNext = (b + 1) - x, toPrev = x - b;
    if (b + 1 < p.boneCount && toNext < 0.25 && u(rng) < 0.4) noisy[static_cast<std::size_t>(v)] = b + 1;
    if (b > 0 && toPrev < 0.25 && u(rng) < 0.4) noisy[static_cast<std::size_t>(v)] = b - 1;
  }
  auto wrong = [&](const Partition& q) {
    // Labels compared by majority: q's label l stands for the bone most of its vertices have.
    std::vector<std::vector<int>> votes(static_cast<std::size_t>(labelCount(q) + 8),
                                        std::vector<int>(static_cast<std::size_t>(p.boneCount), 0));
    for (std::size_t v = 0; v < q.size(); ++v)
      ++votes[static_cast<std::size_t>(q[v])][static_cast<std::size_t>(p.vertexBone[v])];
    int bad = 0;
    for (std::size_t v = 0; v < q.size(); ++v) {
      const auto& vt = votes[static_cast<std::size_t>(q[v])];
      const int major = static_cast<int>(std::max_element(vt.begin(), vt.end()) - vt.begin());
      bad += major != p.vertexBone[v] ? 1 : 0;
    }
    return bad;
  };
  const int wrongBefore = wrong(noisy);
  BoundaryCleanupReport rep;
  const Partition clean = cleanSegmentBoundaries(p.anim, g, noisy, {}, &rep);
  const int wrongAfter = wrong(clean);
  std::printf("wrong vertices %d -> %d, border/area %.4f -> %.4f, %d moved, %d absorbed, %d rounds\n", wrongBefore,
              wrongAfter, rep.before.perArea(), rep.after.perArea(), rep.moved, rep.absorbedComponents, rep.iterations);
  EXPECT_GT(wrongBefore, 30);
  EXPECT_TRUE(labelsConnected(g, clean));
  EXPECT_EQ(labelCount(clean), p.boneCount);
  EXPECT_LE(rep.after.length, rep.before.length);
  EXPECT_LT(rep.after.perArea(), 0.8 * rep.before.perArea());
  EXPECT_LT(wrongAfter, wrongBefore / 4) << "the borders did not move to the bones' motion";
  EXPECT_NEAR(measureBorders(p.anim.faces, p.anim.rest, clean).length, rep.after.length, 1e-12);
}

TEST(SegBoundary, RejectsBadInput) {
  const ProceduralAnimation p = makeCylinderChain(2);
  const MeshGraph g = buildMeshGraph(p.anim);
  EXPECT_THROW(cleanSegmentBoundaries(p.anim, g, Partition(3, 0), {}), strata::InputError);
  BoundaryCleanupOptions o;
  o.iterations = -1;
  EXPECT_THROW(cleanSegmentBoundaries(p.anim, g, p.vertexBone, o), strata::InputError);
  EXPECT_THROW(measureBorders(p.anim.faces, p.anim.rest, Partition(3, 0)), strata::InputError);
}

namespace {
// Rest pose and every `stride`-th frame of a shared animation, at most `count` of them.
MeshAnimation subset(const std::string& name, int count, int stride) {
  MeshAnimation a = loadObjSequence((fs::path(STRATA_TEST_DATA_DIR) / "anim" / name).string());
  std::vector<Eigen::Matrix3Xd> poses;
  for (int t = 0; t < a.poseCount() && static_cast<int>(poses.size()) < count; t += stride)
    poses.push_back(a.poses[static_cast<std::size_t>(t)]);
  a.poses = poses;
  return a;
}

void checkRealCleanup(const std::string& name, int count, int stride) {
  if (!fs::exists(fs::path(STRATA_TEST_DATA_DIR) / "anim" / name))
    GTEST_SKIP() << "shared data absent: " << STRATA_TEST_DATA_DIR << "/anim/" << name;
  const MeshAnimation a = subset(name, count, stride);
  const MeshGraph g = buildMeshGraph(a);
  SegmentationOptions o;
  o.h = {0.05, 0.2};
  o.partition.clusters = 10;
  o.variable = false;
  o.baseline = false;
  const SegmentationResult r = segmentAnimation(a, g, o);
  for (const Resolution& res : r.resolutions) {
    std::printf("%s h=%g: %d -> %d segments, border/area %.4f -> %.4f, %d moved, %d absorbed, %d rounds\n",
                name.c_str(), res.h, labelCount(res.segments), labelCount(res.cleaned), res.cleanup.before.perArea(),
                res.cleanup.after.perArea(), res.cleanup.moved, res.cleanup.absorbedComponents, res.cleanup.iterations);
    ASSERT_EQ(res.cleaned.size(), res.segments.size());
    EXPECT_TRUE(labelsConnected(g, res.cleaned)) << name << " h=" << res.h;
    EXPECT_LE(res.cleanup.after.length, res.cleanup.before.length) << name << " h=" << res.h;
    EXPECT_NEAR(res.cleanup.before.length, measureBorders(a.faces, a.rest, res.segments).length, 1e-9);
    EXPECT_GT(res.cleanup.moved, 0) << name << " h=" << res.h << ": the motion rounds did nothing";
    EXPECT_GT(labelCount(res.cleaned), labelCount(res.segments) / 2) << "segments merged away";
  }
}
}  // namespace

TEST(DataSegBoundary, HorseGallopCleanedSegmentsAreConnectedWithShorterBorders) {
  checkRealCleanup("horse-gallop", 12, 4);
}
TEST(DataSegBoundary, PcowCleanedSegmentsAreConnectedWithShorterBorders) { checkRealCleanup("pcow", 20, 10); }
