// The segmentation on the real animations of shared/data/anim (skipped when absent). Small
// subsets of the poses keep the run short.
#include <filesystem>

#include <gtest/gtest.h>

#include "anim/mesh_animation.h"
#include "anim/segmentation.h"
#include "anim/subdivision.h"
#include "scene/obj.h"
#include "seg_test_util.h"

namespace fs = std::filesystem;
using namespace strata::anim;
using strata::anim::test::refines;

namespace {
// Rest pose and every `stride`-th frame, at most `count` of them.
MeshAnimation loadSubset(const std::string& name, int count, int stride) {
  const fs::path dir = fs::path(STRATA_TEST_DATA_DIR) / "anim" / name;
  const std::vector<std::string> frames = listObjFrames(dir.string());
  MeshAnimation a;
  a.name = name;
  const auto toMatrix = [](const strata::Mesh& m) {
    Eigen::Matrix3Xd x(3, static_cast<Eigen::Index>(m.positions.size()));
    for (std::size_t i = 0; i < m.positions.size(); ++i)
      x.col(static_cast<Eigen::Index>(i)) = Eigen::Vector3d(m.positions[i].x, m.positions[i].y, m.positions[i].z);
    return x;
  };
  const strata::Mesh rest = strata::loadObj((dir.parent_path() / (name + ".obj")).string());
  a.rest = toMatrix(rest);
  a.faces.resize(3, static_cast<Eigen::Index>(rest.triangleCount()));
  for (std::size_t t = 0; t < rest.triangleCount(); ++t)
    for (int c = 0; c < 3; ++c) a.faces(c, static_cast<Eigen::Index>(t)) = static_cast<int>(rest.indices[3 * t + c]);
  for (std::size_t f = 0; f < frames.size() && a.poseCount() < count; f += static_cast<std::size_t>(stride))
    a.poses.push_back(toMatrix(strata::loadObj(frames[f])));
  validateAnimation(a, name);
  return a;
}

bool haveData(const std::string& name) { return fs::exists(fs::path(STRATA_TEST_DATA_DIR) / "anim" / name); }

void checkSegmentation(const MeshAnimation& a, int clusters, int minSegments, int maxSegments) {
  const MeshGraph g = buildMeshGraph(a);
  SegmentationOptions o;
  o.partition.clusters = clusters;
  o.h = {0.001, 0.01, 0.05};
  const SegmentationResult r = segmentAnimation(a, g, o);
  for (const auto& f : r.feature) ASSERT_TRUE(f.allFinite());
  for (const auto& p : r.posePartitions) {
    EXPECT_TRUE(labelsConnected(g, p));
    EXPECT_LE(labelCount(p), clusters);
  }
  int previous = r.overSegmentation.segmentCount();
  for (const auto& res : r.resolutions) {
    EXPECT_TRUE(labelsConnected(g, res.segments));
    EXPECT_TRUE(refines(r.overSegmentation.segments(), res.segments));
    EXPECT_LE(labelCount(res.segments), previous) << "h = " << res.h;
    previous = labelCount(res.segments);
  }
  const int coarse = labelCount(r.resolutions.back().segments);
  EXPECT_GE(coarse, minSegments);
  EXPECT_LE(coarse, maxSegments);
  // Lemma 3.1 on real data: a shuffled reduction order gives the same result.
  const CleaningContext ctx = prepareCleaning(g, r.posePartitions, r.overSegmentation);
  // Resolution falls with h on a doubling grid (default: one reduction round per pose).
  int last = r.overSegmentation.segmentCount();
  for (double h : {0.0005, 0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5}) {
    const int n = labelCount(p2pClean(ctx, {h, 0}));
    EXPECT_LE(n, last) << a.name << " h = " << h;
    last = n;
  }
  for (int rounds : {1, 0}) {
    const Partition ref = p2pClean(ctx, {0.05, 0, rounds});
    for (std::uint64_t seed = 1; seed <= 3; ++seed) EXPECT_EQ(p2pClean(ctx, {0.05, seed, rounds}), ref);
  }
  std::printf("%s: %d vertices, %d poses: over-segmentation %d, h = 0.05 -> %d segments\n", a.name.c_str(),
              a.vertexCount(), a.poseCount(), r.overSegmentation.segmentCount(), coarse);
}
}  // namespace

TEST(DataSegmentation, HorseGallop) {
  if (!haveData("horse-gallop")) GTEST_SKIP() << "shared data absent: " << STRATA_TEST_DATA_DIR << "/anim/horse-gallop";
  const MeshAnimation a = loadSubset("horse-gallop", 12, 4);
  EXPECT_EQ(a.vertexCount(), 8431);
  checkSegmentation(a, 10, 5, 150);
}

TEST(DataSegmentation, Samba) {
  if (!haveData("samba")) GTEST_SKIP() << "shared data absent: " << STRATA_TEST_DATA_DIR << "/anim/samba";
  const MeshAnimation a = loadSubset("samba", 8, 20);
  EXPECT_EQ(a.vertexCount(), 9971);
  checkSegmentation(a, 5, 2, 150);
}

TEST(DataSegmentation, Pcow) {
  if (!haveData("pcow")) GTEST_SKIP() << "shared data absent: " << STRATA_TEST_DATA_DIR << "/anim/pcow";
  const MeshAnimation a = loadSubset("pcow", 20, 10);
  EXPECT_EQ(a.vertexCount(), 2904);
  checkSegmentation(a, 10, 3, 200);
}

TEST(DataSegmentation, SubdividedHorseKeepsTheAnimation) {
  if (!haveData("horse-gallop")) GTEST_SKIP() << "shared data absent: " << STRATA_TEST_DATA_DIR << "/anim/horse-gallop";
  const MeshAnimation a = loadSubset("horse-gallop", 2, 20);
  const MeshAnimation s = subdivideToVertexCount(a, 42321);
  EXPECT_EQ(s.vertexCount(), 42321);
  EXPECT_EQ(s.poseCount(), 2);
  // Original vertices keep their positions in every pose.
  for (int p = 0; p < 2; ++p)
    EXPECT_EQ(s.poses[static_cast<std::size_t>(p)].leftCols(a.vertexCount()), a.poses[static_cast<std::size_t>(p)]);
  const MeshGraph g = buildMeshGraph(s);
  EXPECT_NEAR(g.vertexArea.sum(), buildMeshGraph(a).vertexArea.sum(),
              1e-9 * g.vertexArea.sum());  // flat refinement keeps area
}
