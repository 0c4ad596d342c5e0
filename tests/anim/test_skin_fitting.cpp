// Fitting (thesis 4.1.1): rest-pose and pose-to-pose fitting, affine and rigid; the
// recursion of eq. 4.9-4.11; long chains; degenerate bones; malformed input.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "anim/bones.h"
#include "anim/fitting.h"
#include "anim/skin_error.h"
#include "anim/skin_testdata.h"
#include "core/error.h"

using namespace strata::anim;

namespace {
FitOptions opts(SkinModel model, FitMethod method) {
  FitOptions o;
  o.model = model;
  o.method = method;
  return o;
}
double erms(const MeshAnimation& a, const SkinFit& f) { return skinError(a.rest, a.poses, reproduce(f)).erms; }
double maxTransformDiff(const std::vector<BonePose>& a, const std::vector<BonePose>& b) {
  double m = 0;
  for (std::size_t t = 0; t < a.size(); ++t)
    for (std::size_t k = 0; k < a[t].size(); ++k) m = std::max(m, (a[t][k] - b[t][k]).cwiseAbs().maxCoeff());
  return m;
}
}  // namespace

TEST(SkinFitting, RestPoseLbsRecoversKnownChain) {
  const SkinTestData d = makeRigidChain({});
  const SkinFit f = fitSkin(d.anim, d.weights, opts(SkinModel::Lbs, FitMethod::RestPose));
  EXPECT_LT(erms(d.anim, f), 1e-4);
  EXPECT_LT(maxTransformDiff(f.transforms, d.transforms), 1e-5);
}

TEST(SkinFitting, RestPoseDqsRecoversKnownRigidChain) {
  ChainOptions o;
  o.blendWidth = 0;
  o.model = SkinModel::Dqs;
  const SkinTestData d = makeRigidChain(o);
  const SkinFit f = fitSkin(d.anim, d.weights, opts(SkinModel::Dqs, FitMethod::RestPose));
  EXPECT_LT(erms(d.anim, f), 1e-6);
  EXPECT_LT(maxTransformDiff(f.transforms, d.transforms), 1e-6);
  for (const auto& pose : f.transforms)
    for (const auto& m : pose) EXPECT_NEAR(m.leftCols<3>().determinant(), 1.0, 1e-9);
}

TEST(SkinFitting, PoseToPoseRecoversRigidChainBothModels) {
  ChainOptions o;
  o.blendWidth = 0;
  const SkinTestData d = makeRigidChain(o);
  for (SkinModel m : {SkinModel::Lbs, SkinModel::Dqs}) {
    const SkinFit f = fitSkin(d.anim, d.weights, opts(m, FitMethod::PoseToPose));
    EXPECT_LT(erms(d.anim, f), 1e-5) << toString(m);
    // Q^t = M^t (M^(t-1))^-1 for the rigid chain.
    for (int t = 1; t < f.poseCount(); ++t) {
      const Affine34& mt = d.transforms[static_cast<std::size_t>(t)][2];
      const Affine34& mp = d.transforms[static_cast<std::size_t>(t - 1)][2];
      Affine34 inv;
      inv.leftCols<3>() = mp.leftCols<3>().transpose();
      inv.col(3) = -(mp.leftCols<3>().transpose() * mp.col(3));
      EXPECT_LT((f.transforms[static_cast<std::size_t>(t)][2] - compose(mt, inv)).cwiseAbs().maxCoeff(), 1e-6);
    }
  }
}

TEST(SkinFitting, RecursionEqualsSequentialApplication) {
  // Eq. 4.9 (LBS) and eq. 4.10-4.11 (DQS) give back what eq. 4.7-4.8 applied pose after
  // pose produce.
  const MeshAnimation a = makeDeformableTube(12, 16, 8);
  ClusterOptions co;
  co.bones = 4;
  const SkinWeights w = weightsFromSegments(a, clusterByTrajectories(a, co));
  for (SkinModel m : {SkinModel::Lbs, SkinModel::Dqs}) {
    const SkinFit f = fitSkin(a, w, opts(m, FitMethod::PoseToPose));
    const auto r = reproduce(f), s = reproduceSequential(f);
    for (std::size_t t = 0; t < r.size(); ++t) EXPECT_LT((r[t] - s[t]).cwiseAbs().maxCoeff(), 1e-9) << toString(m);
  }
}

TEST(SkinFitting, LongChainDoesNotDrift) {
  // 200 poses with noise no skin can represent: the composed transforms (eq. 4.9 / 4.10)
  // must stay at the sequential fit's error, and the closed-loop fit keeps the last
  // poses' error at the level of the first ones (no accumulation).
  for (SkinModel model : {SkinModel::Lbs, SkinModel::Dqs}) {
    ChainOptions o;
    o.poses = 200;
    o.ringsPerBone = 3;
    o.ringVertices = 6;
    o.blendWidth = 0;
    SkinTestData d = makeRigidChain(o);
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 1e-3);
    for (auto& p : d.anim.poses)
      for (Eigen::Index i = 0; i < p.size(); ++i) p.data()[i] += noise(rng);
    const SkinFit f = fitSkin(d.anim, d.weights, opts(model, FitMethod::PoseToPose));
    const auto r = reproduce(f), s = reproduceSequential(f);
    std::vector<double> e;
    for (std::size_t t = 0; t < r.size(); ++t) {
      e.push_back(skinError(d.anim.rest, {d.anim.poses[t]}, {r[t]}).erms);
      ASSERT_LT((r[t] - s[t]).cwiseAbs().maxCoeff(), 1e-9) << t;
      ASSERT_TRUE(r[t].allFinite());
    }
    double first = 0, last = 0;
    for (int i = 0; i < 20; ++i) {
      first = std::max(first, e[static_cast<std::size_t>(i)]);
      last = std::max(last, e[e.size() - 1 - static_cast<std::size_t>(i)]);
    }
    EXPECT_LT(last, 1.5 * first) << toString(model);
    const SkinFit direct = fitSkin(d.anim, d.weights, opts(model, FitMethod::RestPose));
    EXPECT_LT(erms(d.anim, f), 1.5 * erms(d.anim, direct)) << toString(model);
    // Fitting from the original pose t-1 (open loop) lets the fitting errors accumulate.
    FitOptions open = opts(model, FitMethod::PoseToPose);
    open.closedLoop = false;
    EXPECT_GT(erms(d.anim, fitSkin(d.anim, d.weights, open)), erms(d.anim, f)) << toString(model);
  }
}

TEST(SkinFitting, PoseToPoseBeatsRestPoseFarFromRest) {
  // The winding tube deforms far from its rest shape (a full turn of twist, bent into an
  // arc): rest-pose fitting blends bone transforms that differ by large rotations,
  // pose-to-pose fitting only small steps (the motivation of 4.1.1).
  const MeshAnimation a = makeWindingTube(30, 1.0, 32, 10);
  ClusterOptions co;
  co.bones = 6;
  const SkinWeights w = weightsFromSegments(a, clusterByTrajectories(a, co));
  for (SkinModel m : {SkinModel::Lbs, SkinModel::Dqs}) {
    const double rest = erms(a, fitSkin(a, w, opts(m, FitMethod::RestPose)));
    const double p2p = erms(a, fitSkin(a, w, opts(m, FitMethod::PoseToPose)));
    EXPECT_LE(p2p, rest) << toString(m);
  }
}

TEST(SkinFitting, DegenerateBonesStayFinite) {
  // Bone 5 drives one vertex, bone 2 none, bone 3 only part of a flat ring (coplanar
  // vertices), bone 4 two vertices (collinear): rank-deficient normal equations, solved by the
  // Tikhonov term toward the prior transform.
  ChainOptions o;
  o.bones = 2;
  o.poses = 6;
  SkinTestData d = makeRigidChain(o);
  SkinWeights w = d.weights;
  w.boneCount = 6;
  w.weight.col(0) << 1, 0, 0, 0;
  w.bone.col(0) << 5, 0, 0, 0;
  for (int j = 1; j < o.ringVertices; ++j) {  // the rest of the first ring: flat (x = 0)
    w.bone.col(j) << 3, 0, 0, 0;
    w.weight.col(j) << 1, 0, 0, 0;
  }
  const int last = d.anim.vertexCount() - 1;
  for (int j : {last, last - 5}) {
    w.bone.col(j) << 4, 0, 0, 0;
    w.weight.col(j) << 1, 0, 0, 0;
  }
  for (SkinModel model : {SkinModel::Lbs, SkinModel::Dqs})
    for (FitMethod method : {FitMethod::RestPose, FitMethod::PoseToPose}) {
      const SkinFit f = fitSkin(d.anim, w, opts(model, method));
      for (const auto& pose : f.transforms)
        for (const auto& m : pose) ASSERT_TRUE(m.allFinite());
      for (const auto& p : reproduce(f)) ASSERT_TRUE(p.allFinite());
      // The bone without vertices keeps its prior: identity for p2p and the first pose.
      EXPECT_LT((f.transforms[0][2] - identityAffine()).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_LT(erms(d.anim, f), 60.0) << toString(model) << " " << toString(method);
    }
  // A single-vertex bone (a point) is fitted by LBS exactly at that vertex.
  const SkinFit f = fitSkin(d.anim, w, opts(SkinModel::Lbs, FitMethod::RestPose));
  const auto r = reproduce(f);
  EXPECT_LT((r[3].col(0) - d.anim.poses[3].col(0)).norm(), 1e-6);
}

TEST(SkinFitting, RejectsMalformedInput) {
  const SkinTestData d = makeRigidChain({});
  const FitOptions o = opts(SkinModel::Lbs, FitMethod::PoseToPose);
  EXPECT_THROW(fitSkin(d.anim.rest, {}, d.weights, o), strata::InputError);
  std::vector<Eigen::Matrix3Xd> poses = d.anim.poses;
  poses[1] = poses[1].leftCols(5).eval();  // eval: assigning a block of itself would read freed memory
  EXPECT_THROW(fitSkin(d.anim.rest, poses, d.weights, o), strata::InputError);
  poses = d.anim.poses;
  poses[2](1, 3) = std::nan("");
  EXPECT_THROW(fitSkin(d.anim.rest, poses, d.weights, o), strata::InputError);
  SkinWeights w = d.weights;
  w.weight(0, 4) = 0.2;  // not convex
  EXPECT_THROW(fitSkin(d.anim, w, o), strata::InputError);
  FitOptions neg = o;
  neg.regularization = -1;
  EXPECT_THROW(fitSkin(d.anim, d.weights, neg), strata::InputError);
}

TEST(SkinBones, TrajectoryClustersAreConnectedAndComplete) {
  const SkinTestData d = makeRigidChain({});
  ClusterOptions co;
  co.bones = 4;
  const std::vector<int> seg = clusterByTrajectories(d.anim, co);
  ASSERT_EQ(static_cast<int>(seg.size()), d.anim.vertexCount());
  std::vector<int> count(4, 0);
  for (int s : seg) ++count[static_cast<std::size_t>(s)];
  for (int c : count) EXPECT_GT(c, 0);
  // The clusters follow the true bones (up to relabeling) for the bulk of the vertices.
  std::vector<std::vector<int>> overlap(4, std::vector<int>(4, 0));
  for (std::size_t j = 0; j < seg.size(); ++j)
    ++overlap[static_cast<std::size_t>(seg[j])][static_cast<std::size_t>(d.segment[j])];
  int agree = 0;
  for (const auto& row : overlap) agree += *std::max_element(row.begin(), row.end());
  EXPECT_GT(agree, 0.85 * d.anim.vertexCount());
  const SkinWeights w = weightsFromSegments(d.anim, seg);
  EXPECT_NO_THROW(validateWeights(w, d.anim.vertexCount(), "w"));
  const SkinFit f = fitSkin(d.anim, w, opts(SkinModel::Lbs, FitMethod::RestPose));
  EXPECT_LT(erms(d.anim, f), 5.0);
}

TEST(SkinBones, RejectsBadSegmentsAndBoneCounts) {
  const SkinTestData d = makeRigidChain({});
  std::vector<int> seg(static_cast<std::size_t>(d.anim.vertexCount()), 0);
  seg[3] = 2;  // id 1 unused
  EXPECT_THROW(weightsFromSegments(d.anim, seg), strata::InputError);
  seg.pop_back();
  EXPECT_THROW(weightsFromSegments(d.anim, seg), strata::InputError);
  ClusterOptions co;
  co.bones = 0;
  EXPECT_THROW(clusterByTrajectories(d.anim, co), strata::InputError);
  co.bones = d.anim.vertexCount() + 1;
  EXPECT_THROW(clusterByTrajectories(d.anim, co), strata::InputError);
}

TEST(SkinFitting, SequenceRefinementNeverRaisesTheError) {
  // FitOptions::refineSweeps (p2p LBS): block coordinate descent on the whole sequence,
  // each step exact, so the error falls monotonically from the greedy closed-loop fit.
  const MeshAnimation a = makeDeformableTube(20, 20, 8);
  ClusterOptions co;
  co.bones = 5;
  const SkinWeights w = weightsFromSegments(a, clusterByTrajectories(a, co));
  double previous = 1e300;
  for (int sweeps : {0, 1, 2, 4}) {
    FitOptions o = opts(SkinModel::Lbs, FitMethod::PoseToPose);
    o.driftBound = 0;  // from the greedy chain (with a bound, anchors may be added after)
    o.refineSweeps = sweeps;
    const SkinFit f = fitSkin(a, w, o);
    const double e = erms(a, f);
    EXPECT_LE(e, previous + 1e-9) << sweeps;
    if (sweeps == 1) {
      EXPECT_LT(e, 0.97 * previous);
    }
    previous = e;
    const auto r = reproduce(f), s = reproduceSequential(f);
    for (std::size_t t = 0; t < r.size(); ++t) ASSERT_LT((r[t] - s[t]).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(SkinFitting, DqsRefinementImprovesOnKabsch) {
  // A DQS-skinned chain with blend zones: per-bone Kabsch ignores the blend; the
  // Levenberg-Marquardt iterations on the DQS objective recover the bones far better.
  ChainOptions o;
  o.model = SkinModel::Dqs;
  o.poses = 6;
  const SkinTestData d = makeRigidChain(o);
  FitOptions kabsch = opts(SkinModel::Dqs, FitMethod::RestPose);
  kabsch.dqsIterations = 0;
  FitOptions lm = kabsch;
  lm.dqsIterations = 5;
  const double e0 = erms(d.anim, fitSkin(d.anim, d.weights, kabsch));
  const double e1 = erms(d.anim, fitSkin(d.anim, d.weights, lm));
  EXPECT_LT(e1, 0.5 * e0);
  EXPECT_LT(e1, 0.05);
}

namespace {
std::vector<double> perPoseErms(const MeshAnimation& a, const SkinFit& f) {
  const auto r = reproduce(f);
  std::vector<double> e;
  for (std::size_t t = 0; t < r.size(); ++t) e.push_back(skinError(a.rest, {a.poses[t]}, {r[t]}).erms);
  return e;
}
}  // namespace

TEST(SkinFitting, DriftBoundKeepsLongDeformableChainWithinRestPoseError) {
  // Issue 7: a long (200 poses), highly deformable chain. The plain greedy p2p chain
  // drifts above the direct (rest-pose) fit's per-pose error; with the drift bound
  // (FitOptions::driftBound = 1, the default) every pose's error is <= the rest-pose
  // fit's at that pose (tolerance: the 1e-7 relative floor), part of the poses are
  // reached by p2p steps (not anchors), and eq. 4.9-4.11 still reproduce the fit.
  const MeshAnimation a = makeDeformableTube(200, 16, 8);
  ClusterOptions co;
  co.bones = 5;
  const SkinWeights w = weightsFromSegments(a, clusterByTrajectories(a, co));
  for (SkinModel m : {SkinModel::Lbs, SkinModel::Dqs}) {
    const SkinFit rest = fitSkin(a, w, opts(m, FitMethod::RestPose));
    const std::vector<double> er = perPoseErms(a, rest);
    FitOptions greedyOptions = opts(m, FitMethod::PoseToPose);
    greedyOptions.driftBound = 0;
    const std::vector<double> eg = perPoseErms(a, fitSkin(a, w, greedyOptions));
    int greedyOver = 0;
    for (std::size_t t = 0; t < er.size(); ++t) greedyOver += eg[t] > 1.01 * er[t] ? 1 : 0;
    EXPECT_GT(greedyOver, 20) << toString(m) << ": the case must make the greedy chain drift";

    const SkinFit f = fitSkin(a, w, opts(m, FitMethod::PoseToPose));
    EXPECT_EQ(f.driftBound, 1.0);
    const std::vector<double> ep = perPoseErms(a, f);
    ASSERT_EQ(ep.size(), 200u);
    const double floorErms = 1e-3;  // the 1e-7 relative floor of the bound, in E_RMS, generously
    for (std::size_t t = 0; t < ep.size(); ++t)
      ASSERT_LE(ep[t], er[t] * (1 + 1e-9) + floorErms) << toString(m) << " pose " << t << " rest " << er[t];
    EXPECT_LE(erms(a, f), erms(a, rest) + 1e-9) << toString(m);
    EXPECT_GT(f.anchorCount(), 0) << toString(m);
    EXPECT_LT(f.anchorCount(), 150) << toString(m) << ": at least a quarter of the poses are p2p steps";
    const auto r = reproduce(f), s = reproduceSequential(f);
    for (std::size_t t = 0; t < r.size(); ++t) ASSERT_LT((r[t] - s[t]).cwiseAbs().maxCoeff(), 1e-9) << t;
    // Refinement sweeps (LBS) keep the bound (poses lifted over it are re-anchored).
    if (m == SkinModel::Lbs) {
      FitOptions ro = opts(m, FitMethod::PoseToPose);
      ro.refineSweeps = 1;
      const SkinFit fr = fitSkin(a, w, ro);
      const std::vector<double> eq = perPoseErms(a, fr);
      for (std::size_t t = 0; t < eq.size(); ++t) ASSERT_LE(eq[t], er[t] * (1 + 1e-9) + floorErms) << "refined " << t;
    }
  }
}

TEST(SkinFitting, DriftBoundAnchorsRestartTheRecursion) {
  // An anchor's transform maps the rest pose: reproduce(), reproduceSequential() and the
  // per-vertex transforms (eq. 4.9 with the restart) agree, and a looser bound needs
  // fewer anchors.
  const MeshAnimation a = makeDeformableTube(60, 12, 8);
  ClusterOptions co;
  co.bones = 4;
  const SkinWeights w = weightsFromSegments(a, clusterByTrajectories(a, co));
  FitOptions o = opts(SkinModel::Lbs, FitMethod::PoseToPose);
  const SkinFit tight = fitSkin(a, w, o);
  o.driftBound = 1.5;
  const SkinFit loose = fitSkin(a, w, o);
  EXPECT_LE(loose.anchorCount(), tight.anchorCount());
  ASSERT_GT(tight.anchorCount(), 0);
  const auto r = reproduce(tight), s = reproduceSequential(tight);
  for (int t = 0; t < tight.poseCount(); ++t) {
    ASSERT_LT((r[static_cast<std::size_t>(t)] - s[static_cast<std::size_t>(t)]).cwiseAbs().maxCoeff(), 1e-9);
    if (tight.isAnchor(t)) {  // from the rest pose alone
      EXPECT_LT((r[static_cast<std::size_t>(t)] - skinLbs(tight.rest, w, tight.transforms[static_cast<std::size_t>(t)]))
                    .cwiseAbs()
                    .maxCoeff(),
                1e-12);
      EXPECT_EQ(tight.driftBlend[static_cast<std::size_t>(t)], -1.0);
    }
  }
  FitOptions bad = o;
  bad.driftBound = -1;
  EXPECT_THROW(fitSkin(a, w, bad), strata::InputError);
}
