// Malformed inputs reach the segmentation as InputError, never as NaN or a crash; and the
// subdivision used to build large cases keeps the animation.
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>

#include <gtest/gtest.h>

#include "anim/mesh_animation.h"
#include "anim/procedural.h"
#include "anim/segmentation.h"
#include "anim/subdivision.h"
#include "core/error.h"

namespace fs = std::filesystem;
using namespace strata::anim;

namespace {
fs::path makeSeq(const std::string& name, const std::vector<std::string>& frames) {
  const fs::path root = fs::temp_directory_path() / ("strata_seg_" + name);
  fs::remove_all(root);
  fs::create_directories(root / name);
  std::ofstream(root / (name + ".obj")) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n";
  for (std::size_t i = 0; i < frames.size(); ++i)
    std::ofstream(root / name / (std::to_string(i + 1) + ".obj")) << frames[i];
  return root / name;
}
const char* kGood = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0.5\nf 1 2 3\nf 2 4 3\n";
}  // namespace

TEST(SegInputs, MalformedSequencesAreRejected) {
  EXPECT_NO_THROW(loadObjSequence(makeSeq("good", {kGood, kGood}).string()));
  EXPECT_THROW(
      loadObjSequence(makeSeq("nan", {kGood, "v 0 0 nan\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n"}).string()),
      strata::InputError);
  EXPECT_THROW(
      loadObjSequence(makeSeq("faces", {kGood, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 1 4 3\n"}).string()),
      strata::InputError);
  EXPECT_THROW(loadObjSequence(makeSeq("count", {kGood, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"}).string()),
               strata::InputError);
  EXPECT_THROW(loadObjSequence(makeSeq("empty", {}).string()), strata::InputError);
  EXPECT_THROW(loadObjSequence((fs::temp_directory_path() / "strata_seg_does_not_exist").string()), strata::InputError);
}

TEST(SegInputs, AnimationsBreakingTheContractAreRejectedBySegmentation) {
  ProceduralAnimation c = makeCylinderChain(2);
  const MeshGraph g = buildMeshGraph(c.anim);
  MeshAnimation bad = c.anim;
  bad.poses[1](0, 3) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(segmentAnimation(bad, g, {}), strata::InputError);
  bad = c.anim;
  bad.poses.clear();
  EXPECT_THROW(segmentAnimation(bad, g, {}), strata::InputError);
  bad = c.anim;
  bad.faces(0, 0) = 100000;
  EXPECT_THROW(segmentAnimation(bad, g, {}), strata::InputError);
  EXPECT_THROW(buildMeshGraph(bad.faces, bad.rest), strata::InputError);
}

TEST(SegInputs, FullyDegenerateAnimationSegmentsWithoutNaN) {
  // Every face collapsed in every pose (and one in the rest pose): the feature falls back to
  // finite values and the pipeline still produces connected segments.
  ProceduralAnimation f = makeWavingFlag(6, 3, 3);
  f.anim.rest.col(1) = f.anim.rest.col(0);          // a zero-area rest face
  for (auto& p : f.anim.poses) p.row(1).setZero();  // flatten y: every pose face degenerate
  for (auto& p : f.anim.poses) p.row(2).setZero();
  const MeshGraph g = buildMeshGraph(f.anim);
  SegmentationOptions o;
  o.partition.clusters = 3;
  const SegmentationResult r = segmentAnimation(f.anim, g, o);
  for (const auto& x : r.feature) EXPECT_TRUE(x.allFinite());
  for (const auto& res : r.resolutions) EXPECT_TRUE(labelsConnected(g, res.segments));
}

TEST(SegInputs, SubdivisionSplitsEveryEdgeAndKeepsOrientation) {
  const ProceduralAnimation c = makeCylinderChain(3);
  const MeshAnimation s = subdivideMidpoint(c.anim);
  const MeshGraph g0 = buildMeshGraph(c.anim);
  EXPECT_EQ(s.vertexCount(), c.anim.vertexCount() + static_cast<int>(g0.edges.size()));
  EXPECT_EQ(s.faceCount(), 4 * c.anim.faceCount());
  for (int target : {s.vertexCount() + 1, s.vertexCount() + 57, 2 * s.vertexCount()}) {
    const MeshAnimation t = subdivideToVertexCount(c.anim, target);
    EXPECT_EQ(t.vertexCount(), target);
    std::map<std::pair<int, int>, int> directed;  // closed, consistently oriented surface
    for (int f = 0; f < t.faceCount(); ++f)
      for (int k = 0; k < 3; ++k) ++directed[{t.faces(k, f), t.faces((k + 1) % 3, f)}];
    for (const auto& [e, n] : directed) {
      EXPECT_EQ(n, 1);
      EXPECT_EQ(directed.count({e.second, e.first}), 1u);
    }
    const MeshGraph g = buildMeshGraph(t);
    EXPECT_NEAR(g.vertexArea.sum(), g0.vertexArea.sum(), 1e-9 * g0.vertexArea.sum());
  }
  EXPECT_EQ(subdivideToVertexCount(c.anim, 5).vertexCount(), c.anim.vertexCount());
}
