// Skinning on the real data of shared/data/anim (skipped when it is absent): the
// ground-truth cylinder and cube recovered; a few poses of horse-gallop and pcow.
#include <filesystem>

#include <gtest/gtest.h>

#include "anim/bones.h"
#include "anim/corrections.h"
#include "anim/skin_error.h"

namespace fs = std::filesystem;
using namespace strata::anim;

namespace {
fs::path animDir(const std::string& name) { return fs::path(STRATA_TEST_DATA_DIR) / "anim" / name; }

void checkGroundTruth(const std::string& name) {
  const fs::path dir = animDir(name);
  if (!fs::exists(dir)) GTEST_SKIP() << "shared data absent: " << dir;
  const GroundTruthSkin gt = loadGroundTruthSkin(dir.string());
  EXPECT_EQ(gt.weights.boneCount, 4);
  EXPECT_LT(gt.dmatResidual, 1e-4);  // the DMAT rows are convex blends of the Tmat bones
  EXPECT_NO_THROW(validateWeights(gt.weights, gt.anim.vertexCount(), name));
  // The ground truth reproduces the poses (the files are LBS data, float-rounded).
  std::vector<Eigen::Matrix3Xd> skinned;
  for (const auto& bones : gt.transforms) skinned.push_back(skinLbs(gt.anim.rest, gt.weights, bones));
  EXPECT_LT(skinError(gt.anim.rest, gt.anim.poses, skinned).erms, 0.01);
  // Rest-pose LBS fitting with the recovered weights recovers the transforms.
  FitOptions o;
  o.method = FitMethod::RestPose;
  const SkinFit fit = fitSkin(gt.anim, gt.weights, o);
  EXPECT_LT(skinError(gt.anim.rest, gt.anim.poses, reproduce(fit)).erms, 0.01);
  double maxDiff = 0;
  for (std::size_t t = 0; t < gt.transforms.size(); ++t)
    for (std::size_t b = 0; b < gt.transforms[t].size(); ++b)
      maxDiff = std::max(maxDiff, (fit.transforms[t][b] - gt.transforms[t][b]).cwiseAbs().maxCoeff());
  EXPECT_LT(maxDiff, 1e-3) << name;
}

MeshAnimation firstPoses(const std::string& name, int poses) {
  MeshAnimation a = loadObjSequence(animDir(name).string());
  if (a.poseCount() > poses) a.poses.resize(static_cast<std::size_t>(poses));
  return a;
}
}  // namespace

TEST(DataSkinGroundTruth, CylinderRecovered) { checkGroundTruth("cylinder"); }
TEST(DataSkinGroundTruth, CubeRecovered) { checkGroundTruth("cube"); }

TEST(DataSkinReal, HorseAndPcowFitAndCorrect) {
  for (const char* name : {"horse-gallop", "pcow"}) {
    if (!fs::exists(animDir(name))) GTEST_SKIP() << "shared data absent: " << animDir(name);
    const MeshAnimation a = firstPoses(name, 8);
    ClusterOptions co;
    co.bones = 10;
    const SkinWeights w = weightsFromSegments(a, clusterByTrajectories(a, co));
    for (SkinModel model : {SkinModel::Lbs, SkinModel::Dqs})
      for (FitMethod method : {FitMethod::RestPose, FitMethod::PoseToPose}) {
        FitOptions o;
        o.model = model;
        o.method = method;
        SkinFit f = fitSkin(a, w, o);
        const double e0 = skinError(a.rest, a.poses, reproduce(f)).erms;
        correctWeights(f, a.poses);
        correctRestVertices(f, a.poses);
        const double e1 = skinError(a.rest, a.poses, reproduce(f)).erms;
        const std::string what = std::string(name) + " " + toString(model) + " " + toString(method);
        EXPECT_TRUE(std::isfinite(e0)) << what;
        EXPECT_LT(e0, 40.0) << what;
        EXPECT_LT(e1, e0) << what;
      }
  }
}
