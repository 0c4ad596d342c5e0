// Alternating optimisation of skins (weights <-> transforms, sound bones) and rigid LBS:
// the error never rises across iterations, degenerate / redundant bones do not survive,
// the sparse convex weight solver is exact, rigid LBS bones are rigid; on the CraGL
// ground truth (data tests) the known weights are recovered from a clustering start.
#include <algorithm>
#include <filesystem>
#include <numeric>
#include <random>

#include <gtest/gtest.h>

#include "anim/alternating.h"
#include "anim/bones.h"
#include "anim/corrections.h"
#include "anim/skin_error.h"
#include "anim/skin_testdata.h"
#include "core/error.h"

namespace fs = std::filesystem;
using namespace strata::anim;

namespace {
SkinWeights labels(const std::vector<int>& label, int bones) {
  SkinWeights w;
  w.resize(static_cast<int>(label.size()), bones);
  for (std::size_t j = 0; j < label.size(); ++j) {
    w.bone(0, static_cast<Eigen::Index>(j)) = label[j];
    w.weight(0, static_cast<Eigen::Index>(j)) = 1.0;
  }
  return w;
}

double rotationError(const Affine34& m) {
  const Eigen::Matrix3d r = m.leftCols<3>();
  return std::max((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(),
                  std::abs(r.determinant() - 1.0));
}
}  // namespace

TEST(SkinAlternating, SparseConvexWeightsAreTheBestFourSparseConvexWeights) {
  std::mt19937 rng(7);
  std::normal_distribution<double> nd;
  for (int trial = 0; trial < 20; ++trial) {
    const int m = 5 + trial % 4;  // 5..8 unknowns: the 4-influence limit binds
    Eigen::MatrixXd a(30, m);
    for (int i = 0; i < a.size(); ++i) a.data()[i] = nd(rng);
    Eigen::VectorXd b(30);
    for (int i = 0; i < 30; ++i) b[i] = nd(rng);
    const Eigen::MatrixXd g = a.transpose() * a;
    const Eigen::VectorXd h = a.transpose() * b;
    Eigen::VectorXd x;
    const double obj = solveSparseConvexWeights(g, h, x);
    EXPECT_NEAR(x.sum(), 1.0, 1e-12);
    EXPECT_GE(x.minCoeff(), 0.0);
    EXPECT_LE((x.array() > 0).count(), kMaxInfluences);
    EXPECT_NEAR(obj, x.dot(g * x) - 2 * h.dot(x), 1e-9 * std::max(1.0, std::abs(obj)));
    // Brute force: the exact convex solver of corrections on every support of size <= 4.
    double best = std::numeric_limits<double>::infinity();
    for (unsigned mask = 1; mask < (1u << m); ++mask) {
      if (__builtin_popcount(mask) > kMaxInfluences) continue;
      std::vector<int> idx;
      for (int i = 0; i < m; ++i)
        if (mask & (1u << i)) idx.push_back(i);
      const int s = static_cast<int>(idx.size());
      Eigen::MatrixXd gs(s, s);
      Eigen::VectorXd hs(s);
      for (int p = 0; p < s; ++p) {
        hs[p] = h[idx[p]];
        for (int q = 0; q < s; ++q) gs(p, q) = g(idx[p], idx[q]);
      }
      const Eigen::VectorXd xs = solveConvexWeights(gs, hs);
      best = std::min(best, xs.dot(gs * xs) - 2 * hs.dot(xs));
    }
    EXPECT_NEAR(obj, best, 1e-7 * std::max(1.0, std::abs(best))) << "trial " << trial;
  }
}

TEST(SkinAlternating, ErrorNeverRisesAcrossIterations) {
  // Non-skeletal data (the deformable tube) so that there is something to gain; rigid LBS,
  // affine LBS and DQS, a fixed number of iterations (tolerance 0).
  const MeshAnimation a = makeDeformableTube(16);
  ClusterOptions co;
  co.bones = 6;
  const SkinWeights w0 = weightsFromSegments(a, clusterByTrajectories(a, co));
  struct Case {
    SkinModel model;
    TransformKind kind;
  };
  for (const Case c : {Case{SkinModel::Lbs, TransformKind::Rigid}, Case{SkinModel::Lbs, TransformKind::Affine},
                       Case{SkinModel::Dqs, TransformKind::Rigid}}) {
    AlternatingOptions o;
    o.model = c.model;
    o.transformKind = c.kind;
    o.maxIterations = c.model == SkinModel::Dqs ? 5 : 12;
    o.tolerance = 0;
    AlternatingReport rep;
    const SkinFit fit = fitAlternating(a.rest, a.poses, w0, o, &rep);
    const std::string what = std::string(toString(c.model)) + " " + toString(c.kind);
    ASSERT_EQ(static_cast<int>(rep.erms.size()), rep.iterations + 1 + rep.finishSteps) << what;
    EXPECT_EQ(rep.iterations, o.maxIterations) << what;
    for (std::size_t i = 1; i < rep.erms.size(); ++i)
      EXPECT_LE(rep.erms[i], rep.erms[i - 1] * (1 + 1e-9)) << what << " iteration " << i;
    EXPECT_LT(rep.erms.back(), 0.9 * rep.erms.front()) << what;
    // The reported error is the fit's real error.
    EXPECT_NEAR(skinError(a.rest, a.poses, reproduce(fit)).erms, rep.erms.back(), 1e-6 * rep.erms.back()) << what;
    EXPECT_NO_THROW(validateWeights(fit.weights, a.vertexCount(), what));
    if (fit.rigidBones())
      for (const auto& pose : fit.transforms)
        for (const auto& m : pose) EXPECT_LT(rotationError(m), 1e-9) << what;
  }
}

TEST(SkinAlternating, RigidLbsFitOfARigidChainIsExactAndRigid) {
  ChainOptions co;
  co.poses = 8;
  const SkinTestData d = makeRigidChain(co);
  FitOptions o;
  o.method = FitMethod::RestPose;
  o.transformKind = TransformKind::Rigid;
  const SkinFit fit = fitSkin(d.anim, d.weights, o);
  EXPECT_LT(skinError(d.anim.rest, d.anim.poses, reproduce(fit)).erms, 1e-3);
  for (const auto& pose : fit.transforms)
    for (const auto& m : pose) EXPECT_LT(rotationError(m), 1e-9);
  // The bone-wise Procrustes refinement never raises a pose's error and improves on Kabsch
  // for blended vertices of non-rigid data.
  const MeshAnimation t = makeDeformableTube(6);
  ClusterOptions cl;
  cl.bones = 5;
  const SkinWeights w = weightsFromSegments(t, clusterByTrajectories(t, cl));
  for (std::size_t p = 0; p < t.poses.size(); ++p) {
    BonePose bones = fitRigidBones(t.rest, t.poses[p], w, 1e-9);
    const double kabsch = (skinLbs(t.rest, w, bones) - t.poses[p]).squaredNorm();
    double last = kabsch;
    for (int sweep = 0; sweep < 4; ++sweep) {
      const double e = refineRigidLbsBones(t.rest, t.poses[p], w, bones, 1);
      EXPECT_LE(e, last * (1 + 1e-12));
      last = e;
    }
    EXPECT_LT(last, kabsch);
  }
}

TEST(SkinAlternating, NoDegenerateOrRedundantBoneSurvives) {
  // A rigid 4-bone chain started from bad bones: bone 0 and bone 1 are the two halves of
  // the true first bone (the same rigid motion: redundant), bone 2 covers the three other
  // true bones except one vertex, which is bone 3 alone (degenerate).
  ChainOptions co;
  co.poses = 10;
  const SkinTestData d = makeRigidChain(co);
  const int n = d.anim.vertexCount();
  std::vector<int> label(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    const double x = d.anim.rest(0, j);
    label[static_cast<std::size_t>(j)] = d.segment[static_cast<std::size_t>(j)] == 0 ? (x < 0.5 ? 0 : 1) : 2;
  }
  int lone = 0;
  for (int j = 0; j < n; ++j)
    if (d.anim.rest(0, j) > d.anim.rest(0, lone)) lone = j;
  label[static_cast<std::size_t>(lone)] = 3;
  const SkinWeights w0 = labels(label, 4);
  {
    SkinFit start = fitSkin(d.anim.rest, d.anim.poses, w0, [] {
      FitOptions o;
      o.method = FitMethod::RestPose;
      o.transformKind = TransformKind::Rigid;
      return o;
    }());
    const std::vector<int> bad = unsoundBones(start, 0, 2e-3);
    EXPECT_NE(std::find(bad.begin(), bad.end(), 3), bad.end()) << "the single-vertex bone is degenerate";
    EXPECT_TRUE(std::find(bad.begin(), bad.end(), 0) != bad.end() || std::find(bad.begin(), bad.end(), 1) != bad.end())
        << "one half of the first bone is redundant";
  }
  AlternatingOptions o;
  o.maxIterations = 40;
  o.tolerance = 1e-6;
  AlternatingReport rep;
  const SkinFit fit = fitAlternating(d.anim.rest, d.anim.poses, w0, o, &rep);
  std::printf("re-initialised %d, rolled back %d, unsound left %d, E_RMS %.4f -> %.4f in %d iterations\n",
              rep.reinitialised, rep.rolledBack, rep.degenerateLeft, rep.erms.front(), rep.erms.back(), rep.iterations);
  for (const auto& e : rep.events) std::printf("  %s\n", e.c_str());
  EXPECT_GE(rep.reinitialised, 2);
  EXPECT_EQ(rep.degenerateLeft, 0);
  EXPECT_TRUE(unsoundBones(fit, 0, 2e-3).empty());
  for (std::size_t i = 1; i < rep.erms.size(); ++i) EXPECT_LE(rep.erms[i], rep.erms[i - 1] * (1 + 1e-9)) << i;
  // Sound bones recover the chain closely (the start's error is that of a merged bone).
  EXPECT_LT(rep.erms.back(), 0.1 * rep.erms.front());
  EXPECT_LT(rep.erms.back(), 2.0);
}

TEST(SkinAlternating, RejectsBadOptions) {
  const SkinTestData d = makeRigidChain({});
  AlternatingOptions o;
  o.tolerance = -1;
  EXPECT_THROW(fitAlternating(d.anim.rest, d.anim.poses, d.weights, o), strata::InputError);
  o.tolerance = 1e-3;
  o.maxIterations = -2;
  EXPECT_THROW(fitAlternating(d.anim.rest, d.anim.poses, d.weights, o), strata::InputError);
}

namespace {
// The recovered weights against the ground truth, bones matched by the permutation of
// least weight difference (4 bones: 24 permutations). Returns the mean |w - w_gt|.
double weightDifference(const SkinWeights& w, const SkinWeights& gt) {
  const Eigen::MatrixXd a = w.dense(), b = gt.dense();
  std::vector<int> perm(static_cast<std::size_t>(b.rows()));
  std::iota(perm.begin(), perm.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    double e = 0;
    for (Eigen::Index r = 0; r < b.rows(); ++r)
      e += (a.row(perm[static_cast<std::size_t>(r)]) - b.row(r)).cwiseAbs().sum();
    best = std::min(best, e / static_cast<double>(b.cols()));
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

void recoverGroundTruth(const std::string& name) {
  const fs::path dir = fs::path(STRATA_TEST_DATA_DIR) / "anim" / name;
  if (!fs::exists(dir)) GTEST_SKIP() << "shared data absent: " << dir;
  const GroundTruthSkin gt = loadGroundTruthSkin(dir.string());
  ClusterOptions co;
  co.bones = gt.weights.boneCount;
  const SkinWeights w0 = weightsFromSegments(gt.anim, clusterByTrajectories(gt.anim, co));
  AlternatingOptions o;
  o.transformKind = TransformKind::Rigid;  // the CraGL bones are rotations + translations
  o.maxIterations = 60;
  o.tolerance = 1e-7;
  AlternatingReport rep;
  const SkinFit fit = fitAlternating(gt.anim.rest, gt.anim.poses, w0, o, &rep);
  const double start = weightDifference(w0, gt.weights), end = weightDifference(fit.weights, gt.weights);
  std::printf("%s: mean |w - w_gt| per vertex %.4f (clustering start) -> %.4f, E_RMS %.4f -> %.4f, %d iterations\n",
              name.c_str(), start, end, rep.erms.front(), rep.erms.back(), rep.iterations);
  EXPECT_LT(end, 0.01) << name;
  EXPECT_LT(end, start) << name;
  EXPECT_LT(rep.erms.back(), 0.05) << name;
}
}  // namespace

TEST(DataSkinGroundTruth, CylinderWeightsRecoveredByAlternation) { recoverGroundTruth("cylinder"); }
TEST(DataSkinGroundTruth, CubeWeightsRecoveredByAlternation) { recoverGroundTruth("cube"); }
