// Skinning models (thesis 2.3): dual quaternions, rigid / LBS (eq. 2.3) / DQS (eq. 2.5),
// the packed GPU layout, weight validation.
#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "anim/dual_quaternion.h"
#include "anim/fitting.h"
#include "anim/skin_testdata.h"
#include "anim/skinning.h"
#include "core/error.h"

using namespace strata::anim;

namespace {
Affine34 rigid(double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& t) {
  Affine34 m;
  m.leftCols<3>() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  m.col(3) = t;
  return m;
}
}  // namespace

TEST(SkinDualQuat, RoundTripAndPointTransform) {
  const Affine34 m = rigid(1.1, {1, 2, 3}, {0.5, -2, 3});
  const DualQuat q = DualQuat::fromMatrix(m);
  EXPECT_LT((q.toMatrix() - m).norm(), 1e-12);
  const Eigen::Vector3d x(0.3, -0.7, 2.0);
  EXPECT_LT((q.transformPoint(x) - (m.leftCols<3>() * x + m.col(3))).norm(), 1e-12);
}

TEST(SkinDualQuat, CompositionMatchesMatrices) {
  const Affine34 a = rigid(0.4, {0, 1, 0}, {1, 0, 0}), b = rigid(-2.0, {1, 1, 0}, {0, 2, -1});
  const DualQuat q = DualQuat::fromMatrix(a) * DualQuat::fromMatrix(b);
  EXPECT_LT((q.toMatrix() - compose(a, b)).norm(), 1e-12);
}

TEST(SkinDualQuat, BlendHandlesAntipodalQuaternions) {
  DualQuat q = DualQuat::fromMatrix(rigid(0.7, {0, 0, 1}, {1, 2, 3}));
  DualQuat neg = q;
  neg.real.coeffs() *= -1;
  neg.dual.coeffs() *= -1;  // the same transform
  const DualQuat pair[2] = {q, neg};
  const double w[2] = {0.5, 0.5};
  EXPECT_LT((blendDualQuats(pair, w, 2).toMatrix() - q.toMatrix()).norm(), 1e-12);
  const double zero[2] = {0, 0};
  EXPECT_LT((blendDualQuats(pair, zero, 2).toMatrix() - identityAffine()).norm(), 1e-12);
}

TEST(SkinModels, DqsPreservesVolumeWhereLbsCollapses) {
  // Candy wrapper: a vertex at distance 1 from the x axis, weights 1/2 between the
  // identity and a 180 degree twist about x. LBS averages the matrices (the vertex
  // collapses onto the axis); DQS blends the rotations (90 degrees, distance kept).
  Eigen::Matrix3Xd rest(3, 1);
  rest << 0, 1, 0;
  SkinWeights w;
  w.resize(1, 2);
  w.bone(0, 0) = 0;
  w.bone(1, 0) = 1;
  w.weight(0, 0) = 0.5;
  w.weight(1, 0) = 0.5;
  const BonePose bones{identityAffine(), rigid(M_PI * 0.999, {1, 0, 0}, {0, 0, 0})};
  const Eigen::Vector3d lbs = skinLbs(rest, w, bones).col(0);
  const Eigen::Vector3d dqs = skinDqs(rest, w, toDualQuats(bones)).col(0);
  EXPECT_LT(lbs.norm(), 0.01);
  EXPECT_NEAR(dqs.norm(), 1.0, 1e-9);
}

TEST(SkinModels, SingleInfluenceModelsAgree) {
  ChainOptions o;
  o.blendWidth = 0;  // every vertex follows one bone: rigid = LBS = DQS
  o.poses = 3;
  const SkinTestData d = makeRigidChain(o);
  for (const auto& bones : d.transforms) {
    const Eigen::Matrix3Xd lbs = skinLbs(d.anim.rest, d.weights, bones);
    EXPECT_LT((skinRigid(d.anim.rest, d.weights, bones) - lbs).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((skinDqs(d.anim.rest, d.weights, toDualQuats(bones)) - lbs).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(SkinModels, PackedFloatLayoutMatchesReference) {
  ChainOptions o;
  o.poses = 4;
  const SkinTestData d = makeRigidChain(o);
  std::vector<float> rest;
  for (Eigen::Index j = 0; j < d.anim.rest.cols(); ++j)
    for (int c = 0; c < 3; ++c) rest.push_back(static_cast<float>(d.anim.rest(c, j)));
  const GpuInfluences inf = packInfluences(d.weights);
  ASSERT_EQ(inf.bone.size(), 4u * static_cast<std::size_t>(d.anim.vertexCount()));
  for (const auto& bones : d.transforms) {
    const std::vector<float> m = packBoneMatrices(bones);
    ASSERT_EQ(m.size(), 12u * bones.size());
    const auto lbs = skinPackedLbs(rest, inf, m);
    const auto dq = toDualQuats(bones);
    const auto dqs = skinPackedDqs(rest, inf, packDualQuats(dq));
    const Eigen::Matrix3Xd refL = skinLbs(d.anim.rest, d.weights, bones), refD = skinDqs(d.anim.rest, d.weights, dq);
    for (Eigen::Index j = 0; j < refL.cols(); ++j)
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(lbs[static_cast<std::size_t>(3 * j + c)], refL(c, j), 1e-5);
        EXPECT_NEAR(dqs[static_cast<std::size_t>(3 * j + c)], refD(c, j), 1e-5);
      }
  }
}

TEST(SkinModels, NearestRigidRemovesReflection) {
  Affine34 m = identityAffine();
  m(2, 2) = -1.0;  // a mirror
  m(0, 1) = 0.2;
  const Affine34 r = nearestRigid(m);
  EXPECT_NEAR(r.leftCols<3>().determinant(), 1.0, 1e-12);
  EXPECT_LT((r.leftCols<3>() * r.leftCols<3>().transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(SkinModels, ValidateWeightsRejectsMalformed) {
  SkinWeights w;
  w.resize(2, 3);
  w.weight(0, 0) = 1;
  w.weight(0, 1) = 1;
  EXPECT_NO_THROW(validateWeights(w, 2, "w"));
  EXPECT_THROW(validateWeights(w, 3, "w"), strata::InputError);  // wrong vertex count
  SkinWeights bad = w;
  bad.weight(0, 1) = 0.7;  // not convex
  EXPECT_THROW(validateWeights(bad, 2, "w"), strata::InputError);
  bad = w;
  bad.weight(0, 1) = 1.5;
  bad.weight(1, 1) = -0.5;  // negative
  EXPECT_THROW(validateWeights(bad, 2, "w"), strata::InputError);
  bad = w;
  bad.bone(0, 1) = 3;  // out of range
  EXPECT_THROW(validateWeights(bad, 2, "w"), strata::InputError);
  bad = w;
  bad.weight(0, 1) = std::nan("");
  EXPECT_THROW(validateWeights(bad, 2, "w"), strata::InputError);
}

TEST(SkinModels, DenseRoundTripKeepsFourLargest) {
  Eigen::MatrixXd d(6, 1);
  d << 0.1, 0.3, 0.05, 0.25, 0.2, 0.1;
  const SkinWeights w = SkinWeights::fromDense(d);
  EXPECT_NEAR(w.weight.col(0).sum(), 1.0, 1e-12);
  const Eigen::MatrixXd back = w.dense();
  EXPECT_EQ(back(2, 0), 0.0);  // the smallest were dropped
  EXPECT_NEAR(back(1, 0) / back(3, 0), 0.3 / 0.25, 1e-12);
}
