// glTF animations baked to poses: a skin (simple_skin) and morph targets
// (AnimatedMorphCube) from the Debian package assimp-testmodels, skipped when absent;
// broken files from the same package must give InputError.
#include <filesystem>

#include <gtest/gtest.h>

#include "anim/gltf_animation.h"
#include "anim/segmentation.h"
#include "core/error.h"

namespace fs = std::filesystem;
using namespace strata::anim;

namespace {
const fs::path kModels = "/usr/share/assimp/models/glTF2";
}

TEST(SegGltf, SimpleSkinIsBakedWithLinearBlendSkinning) {
  const fs::path f = kModels / "simple_skin" / "simple_skin.gltf";
  if (!fs::exists(f)) GTEST_SKIP() << "assimp-testmodels not installed: " << f;
  GltfBakeOptions o;
  o.poses = 12;
  const MeshAnimation a = loadGltfAnimation(f.string(), o);
  EXPECT_EQ(a.vertexCount(), 10);
  EXPECT_EQ(a.faceCount(), 8);
  EXPECT_EQ(a.poseCount(), 12);
  // The bottom row (y = 0) is bound to the root joint only and never moves; the top row
  // (y = 2) follows the rotating joint.
  double bottomMotion = 0, topMotion = 0;
  for (const auto& p : a.poses)
    for (int v = 0; v < a.vertexCount(); ++v) {
      const double d = (p.col(v) - a.rest.col(v)).norm();
      if (a.rest(1, v) < 1e-9) bottomMotion = std::max(bottomMotion, d);
      if (a.rest(1, v) > 2 - 1e-9) topMotion = std::max(topMotion, d);
    }
  EXPECT_LT(bottomMotion, 1e-9);
  EXPECT_GT(topMotion, 0.3);
  // Segmentable end to end.
  const MeshGraph g = buildMeshGraph(a);
  SegmentationOptions so;
  so.partition.clusters = 2;
  so.h = {0.1};
  const SegmentationResult r = segmentAnimation(a, g, so);
  EXPECT_GE(labelCount(r.resolutions[0].segments), 1);
}

TEST(SegGltf, MorphCubeIsWeldedAndMorphs) {
  const fs::path f = kModels / "glTF-Sample-Models" / "AnimatedMorphCube-glTF" / "AnimatedMorphCube.gltf";
  if (!fs::exists(f)) GTEST_SKIP() << "assimp-testmodels not installed: " << f;
  const MeshAnimation a = loadGltfAnimation(f.string());
  EXPECT_EQ(a.vertexCount(), 8);  // 24 attribute-split corners welded to the cube's 8
  EXPECT_EQ(a.faceCount(), 12);
  EXPECT_GT(a.poseCount(), 50);  // 4.2 s at 24 fps
  double motion = 0;
  for (const auto& p : a.poses) motion = std::max(motion, (p - a.rest).cwiseAbs().maxCoeff());
  EXPECT_GT(motion, 0.005);
  GltfBakeOptions unwelded;
  unwelded.weld = false;
  unwelded.poses = 3;
  EXPECT_EQ(loadGltfAnimation(f.string(), unwelded).vertexCount(), 24);
}

TEST(SegGltf, BrokenFilesAreRejected) {
  if (!fs::exists(kModels)) GTEST_SKIP() << "assimp-testmodels not installed";
  EXPECT_THROW(loadGltfAnimation((kModels / "does-not-exist.gltf").string()), strata::InputError);
  // Must fail: indices out of range, a missing .bin, a node cycle, infinite positions.
  int tried = 0;
  for (const char* dir : {"IndexOutOfRange", "MissingBin", "RecursiveNodes", "BoxWithInfinites-glTF-Binary"}) {
    if (!fs::exists(kModels / dir)) continue;
    for (const auto& e : fs::directory_iterator(kModels / dir)) {
      const std::string ext = e.path().extension().string();
      if (ext != ".gltf" && ext != ".glb") continue;
      ++tried;
      EXPECT_THROW(loadGltfAnimation(e.path().string()), strata::InputError) << e.path();
    }
  }
  EXPECT_GE(tried, 4);
  // Type errors in fields the baking does not read are tolerated; what loads is valid.
  if (fs::exists(kModels / "wrongTypes"))
    for (const auto& e : fs::directory_iterator(kModels / "wrongTypes")) {
      if (e.path().extension() != ".gltf") continue;
      try {
        validateAnimation(loadGltfAnimation(e.path().string()), e.path().string());
      } catch (const strata::InputError&) {
      }
    }
}
