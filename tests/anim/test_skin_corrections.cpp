// Corrections (thesis 4.1.2): the convex least squares of eq. 4.13-4.15, rest-pose vertex
// corrections (eq. 4.12) and weight corrections.
#include <random>

#include <gtest/gtest.h>

#include "anim/bones.h"
#include "anim/corrections.h"
#include "anim/skin_error.h"
#include "anim/skin_testdata.h"
#include "core/error.h"

using namespace strata::anim;

TEST(SkinConvexWeights, InteriorOptimumIsTheUnconstrainedOne) {
  Eigen::MatrixXd a(6, 3);
  a << 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 0, 0, 1, 1, 2, 0, 1;
  const Eigen::Vector3d w(0.2, 0.5, 0.3);
  const Eigen::VectorXd b = a * w;
  const Eigen::VectorXd x = solveConvexWeights(a.transpose() * a, a.transpose() * b);
  EXPECT_LT((x - w).norm(), 1e-8);
}

TEST(SkinConvexWeights, MatchesBruteForceOnTheSimplex) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::MatrixXd a(8, 3);
    Eigen::VectorXd b(8);
    for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = g(rng);
    for (Eigen::Index i = 0; i < b.size(); ++i) b[i] = 2.0 * g(rng);
    const Eigen::VectorXd x = solveConvexWeights(a.transpose() * a, a.transpose() * b);
    EXPECT_NEAR(x.sum(), 1.0, 1e-12);
    EXPECT_GE(x.minCoeff(), 0.0);
    double best = 1e300;
    const int steps = 200;
    for (int i = 0; i <= steps; ++i)
      for (int j = 0; i + j <= steps; ++j) {
        const Eigen::Vector3d y(double(i) / steps, double(j) / steps, double(steps - i - j) / steps);
        best = std::min(best, (a * y - b).squaredNorm());
      }
    EXPECT_LE((a * x - b).squaredNorm(), best + 1e-9);
  }
}

TEST(SkinConvexWeights, RejectsTooManyUnknowns) {
  EXPECT_THROW(solveConvexWeights(Eigen::MatrixXd::Identity(9, 9), Eigen::VectorXd::Zero(9)), strata::InputError);
}

namespace {
struct Case {
  MeshAnimation anim;
  SkinWeights weights;
};
Case deformable() {
  Case c;
  c.anim = makeDeformableTube(16, 24, 10);
  ClusterOptions co;
  co.bones = 5;
  c.weights = weightsFromSegments(c.anim, clusterByTrajectories(c.anim, co));
  return c;
}
double erms(const MeshAnimation& a, const SkinFit& f) { return skinError(a.rest, a.poses, reproduce(f)).erms; }
}  // namespace

TEST(SkinCorrections, VertexAndWeightCorrectionsLowerTheError) {
  const Case c = deformable();
  for (SkinModel model : {SkinModel::Lbs, SkinModel::Dqs})
    for (FitMethod method : {FitMethod::RestPose, FitMethod::PoseToPose}) {
      FitOptions o;
      o.model = model;
      o.method = method;
      SkinFit f = fitSkin(c.anim, c.weights, o);
      const double e0 = erms(c.anim, f);
      const CorrectionReport rw = correctWeights(f, c.anim.poses);
      const double e1 = erms(c.anim, f);
      EXPECT_NO_THROW(validateWeights(f.weights, c.anim.vertexCount(), "corrected"));
      const CorrectionReport rv = correctRestVertices(f, c.anim.poses);
      const double e2 = erms(c.anim, f);
      const std::string what = std::string(toString(model)) + " " + toString(method);
      EXPECT_LE(e1, e0 + 1e-12) << what;
      EXPECT_LT(e2, e1) << what;
      EXPECT_NEAR(rv.ermsAfter, e2, 1e-9) << what;
      EXPECT_NEAR(rw.ermsAfter, e1, 1e-9) << what;
    }
}

TEST(SkinCorrections, WeightCorrectionRecoversBlendWeights) {
  // Rest-pose LBS of the known chain, started from rigid (dominant-bone) weights: the
  // corrected weights restore the blend zones, the error drops by far.
  const SkinTestData d = makeRigidChain({});
  SkinWeights rigid = d.weights;
  for (int j = 0; j < rigid.vertexCount(); ++j) {
    const int s = rigid.dominantSlot(j);
    for (int k = 0; k < kMaxInfluences; ++k) rigid.weight(k, j) = k == s ? 1.0 : 0.0;
  }
  FitOptions o;
  o.method = FitMethod::RestPose;
  SkinFit f = fitSkin(d.anim, rigid, o);
  const double before = erms(d.anim, f);
  const CorrectionReport r = correctWeights(f, d.anim.poses);
  EXPECT_TRUE(r.accepted);
  EXPECT_LT(r.ermsAfter, 0.5 * before);
}

TEST(SkinCorrections, RejectsPoseCountMismatch) {
  const Case c = deformable();
  SkinFit f = fitSkin(c.anim, c.weights, {});
  std::vector<Eigen::Matrix3Xd> fewer(c.anim.poses.begin(), c.anim.poses.end() - 1);
  EXPECT_THROW(correctRestVertices(f, fewer), strata::InputError);
  EXPECT_THROW(correctWeights(f, fewer), strata::InputError);
}
