// Skinning on the real data of shared/data/anim (skipped when it is absent): the
// ground-truth cylinder and cube recovered; a few poses of horse-gallop and pcow; the
// whole 204-pose pcow chain within the rest-pose fit's per-pose error (issue 7).
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "anim/alternating.h"
#include "anim/bones.h"
#include "anim/corrections.h"
#include "anim/fitting.h"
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

TEST(DataSkinReal, PcowPoseToPoseChainStaysWithinRestPoseError) {
  // Issue 7 on the highly deformable pcow, all 204 poses (10 bones to keep it short): the
  // greedy p2p chain drifts far above the direct fit (per pose up to several times its
  // error); with the drift bound (the default) every pose stays at or under the rest-pose
  // fit's per-pose E_RMS, and part of the chain is p2p steps, not anchors.
  const fs::path dir = animDir("pcow");
  if (!fs::exists(dir)) GTEST_SKIP() << "shared data absent: " << dir;
  const MeshAnimation a = loadObjSequence(dir.string());
  ASSERT_GE(a.poseCount(), 175);
  ClusterOptions co;
  co.bones = 10;
  const SkinWeights w = weightsFromSegments(a, clusterByTrajectories(a, co));
  auto perPose = [&](const SkinFit& f) {
    const auto r = reproduce(f);
    std::vector<double> e;
    for (std::size_t t = 0; t < r.size(); ++t) e.push_back(skinError(a.rest, {a.poses[t]}, {r[t]}).erms);
    return e;
  };
  for (SkinModel model : {SkinModel::Lbs, SkinModel::Dqs}) {
    FitOptions o;
    o.model = model;
    o.method = FitMethod::RestPose;
    const std::vector<double> er = perPose(fitSkin(a, w, o));
    o.method = FitMethod::PoseToPose;
    o.driftBound = 0;
    const std::vector<double> eg = perPose(fitSkin(a, w, o));
    double worstGreedy = 0;
    for (std::size_t t = 1; t < er.size(); ++t) worstGreedy = std::max(worstGreedy, eg[t] / er[t]);
    EXPECT_GT(worstGreedy, 1.5) << toString(model) << ": the greedy chain is expected to drift here";
    o.driftBound = 1.0;
    const SkinFit f = fitSkin(a, w, o);
    const std::vector<double> ep = perPose(f);
    for (std::size_t t = 0; t < ep.size(); ++t)
      ASSERT_LE(ep[t], er[t] * (1 + 1e-9) + 1e-3) << toString(model) << " pose " << t;
    EXPECT_LT(f.anchorCount(), static_cast<int>(ep.size()) * 3 / 4) << toString(model);
    const auto r = reproduce(f), s = reproduceSequential(f);
    for (std::size_t t = 0; t < r.size(); ++t) ASSERT_LT((r[t] - s[t]).cwiseAbs().maxCoeff(), 1e-9) << t;
    std::printf("  pcow %s: %d anchors in %d poses, worst greedy/rest %.2f\n", toString(model), f.anchorCount(),
                f.poseCount(), worstGreedy);
  }
}

// Issue 16: no degenerate or redundant bone survives the alternation on real data, and
// the sound-bone finishing phase does not raise the error. Horse-gallop, every 4th pose
// (12), 30 trajectory-clustered rigid LBS bones: without the finishing phase the
// alternation ends with unsound bones (checked, so the test exercises the phase).
TEST(DataSkinReal, HorseNoDegenerateBoneSurvives) {
  if (!fs::exists(animDir("horse-gallop"))) GTEST_SKIP() << "shared data absent: " << animDir("horse-gallop");
  MeshAnimation a = loadObjSequence(animDir("horse-gallop").string());
  std::vector<Eigen::Matrix3Xd> poses;
  for (int t = 0; t < a.poseCount(); t += 4) poses.push_back(a.poses[static_cast<std::size_t>(t)]);
  a.poses = poses;
  ClusterOptions co;
  co.bones = 30;
  const SkinWeights w = weightsFromSegments(a, clusterByTrajectories(a, co));
  AlternatingOptions o;
  o.threads = 2;
  o.finishSoundBones = false;
  AlternatingReport plain;
  const SkinFit f0 = fitAlternating(a.rest, a.poses, w, o, &plain);
  o.finishSoundBones = true;
  AlternatingReport rep;
  const SkinFit f1 = fitAlternating(a.rest, a.poses, w, o, &rep);
  std::printf("without finishing: %d unsound, E_RMS %.4f; with: %d unsound, E_RMS %.4f -> %.4f, %d bones, %d removed\n",
              plain.degenerateLeft, plain.erms.back(), rep.degenerateLeft, rep.errBeforeFinish, rep.erms.back(),
              rep.bones, rep.removed);
  for (const auto& e : rep.events) std::printf("  %s\n", e.c_str());
  EXPECT_GT(plain.degenerateLeft, 0) << "the data no longer exercises the finishing phase";
  EXPECT_EQ(rep.degenerateLeft, 0);
  EXPECT_TRUE(unsoundBones(f1, 0, o.duplicateTolerance).empty());
  EXPECT_EQ(f1.boneCount(), rep.bones);
  EXPECT_EQ(rep.bones, 30 - rep.removed);
  EXPECT_NEAR(rep.errBeforeFinish, plain.erms.back(), 1e-9);
  EXPECT_LE(rep.erms.back(), rep.errBeforeFinish * (1 + 1e-9)) << "the finishing phase raised the error";
  EXPECT_NEAR(skinError(a.rest, a.poses, reproduce(f1)).erms, rep.erms.back(), 1e-6 * rep.erms.back());
  EXPECT_NO_THROW(validateWeights(f1.weights, a.vertexCount(), "horse-gallop"));
}
