// Editing (thesis 4.1.3): pose edits propagate by eq. 4.18-4.19; rest-pose edits.
#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "anim/editing.h"
#include "anim/skin_testdata.h"
#include "core/error.h"

using namespace strata::anim;

namespace {
SkinFit chainFit(SkinModel model, SkinTestData& d) {
  ChainOptions o;
  o.poses = 8;
  o.model = model;
  d = makeRigidChain(o);
  FitOptions f;
  f.model = model;
  f.method = FitMethod::PoseToPose;
  f.driftBound = 0;  // the pure chain (no anchors): eq. 4.18 propagates to every later pose
  return fitSkin(d.anim, d.weights, f);
}
// An edit of pose e that the skin can represent: bone 2's step transform rotated further.
Eigen::Matrix3Xd editedPose(const SkinFit& fit, int e) {
  std::vector<Eigen::Matrix3Xd> r = reproduce(fit);
  const Eigen::Matrix3Xd prev = e > 0 ? r[static_cast<std::size_t>(e - 1)] : fit.rest;
  BonePose q = fit.transforms[static_cast<std::size_t>(e)];
  Affine34 extra = identityAffine();
  extra.leftCols<3>() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  extra.col(3) = Eigen::Vector3d(2.5, 0, 0) - extra.leftCols<3>() * Eigen::Vector3d(2.5, 0, 0);
  for (std::size_t b = 2; b < q.size(); ++b) q[b] = compose(extra, q[b]);
  return applyBones(fit, prev, q);
}
}  // namespace

TEST(SkinEditing, PoseEditPropagatesByEq418) {
  SkinTestData d;
  SkinFit fit = chainFit(SkinModel::Lbs, d);
  const auto before = reproduce(fit);
  const int e = 3;
  const Eigen::Matrix3Xd edited = editedPose(fit, e);
  SkinFit ed = fit;
  editPose(ed, e, edited);
  const auto after = reproduce(ed);
  for (int t = 0; t < e; ++t)
    EXPECT_EQ((after[static_cast<std::size_t>(t)] - before[static_cast<std::size_t>(t)]).norm(), 0.0);
  EXPECT_LT((after[static_cast<std::size_t>(e)] - edited).cwiseAbs().maxCoeff(), 1e-6);
  // Only Q^e changed.
  for (int t = 0; t < fit.poseCount(); ++t)
    if (t != e) {
      EXPECT_EQ(ed.transforms[static_cast<std::size_t>(t)], fit.transforms[static_cast<std::size_t>(t)]);
    }
  // Later poses: T_j^t = T_j^(t,e+1) (sum_b w Q~^e) T_j^(e-1,1) v_j (eq. 4.18, products of eq. 4.19).
  for (int t = e + 1; t < fit.poseCount(); ++t) {
    EXPECT_GT((after[static_cast<std::size_t>(t)] - before[static_cast<std::size_t>(t)]).cwiseAbs().maxCoeff(), 0.05);
    for (int j = 0; j < d.anim.vertexCount(); j += 7) {
      const Affine34 m = compose(composedRange(ed, j, e + 1, t),
                                 compose(blendMatrix(ed.weights, j, ed.transforms[static_cast<std::size_t>(e)]),
                                         composedRange(ed, j, 0, e - 1)));
      const Eigen::Vector3d v = m.leftCols<3>() * ed.rest.col(j) + m.col(3);
      EXPECT_LT((v - after[static_cast<std::size_t>(t)].col(j)).norm(), 1e-9);
    }
  }
}

TEST(SkinEditing, DqsPoseEditPropagates) {
  SkinTestData d;
  SkinFit fit = chainFit(SkinModel::Dqs, d);
  const auto before = reproduce(fit);
  const Eigen::Matrix3Xd edited = editedPose(fit, 2);
  editPose(fit, 2, edited);
  const auto after = reproduce(fit);
  EXPECT_EQ((after[1] - before[1]).norm(), 0.0);
  EXPECT_LT((after[2] - edited).cwiseAbs().maxCoeff(),
            0.05);  // weighted-Kabsch refit of a DQS-blended edit: close, not exact
  EXPECT_GT((after[5] - before[5]).cwiseAbs().maxCoeff(), 0.05);
}

TEST(SkinEditing, NoOpEditChangesNothing) {
  SkinTestData d;
  SkinFit fit = chainFit(SkinModel::Lbs, d);
  const auto before = reproduce(fit);
  editPose(fit, 4, before[4]);
  const auto after = reproduce(fit);
  for (std::size_t t = 0; t < after.size(); ++t) EXPECT_LT((after[t] - before[t]).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(SkinEditing, RestPoseEditAppliesTheSameTransforms) {
  SkinTestData d;
  SkinFit fit = chainFit(SkinModel::Lbs, d);
  std::vector<Affine34> t5;
  forEachVertexTransform(fit, [&](int t, const std::vector<Affine34>& tj) {
    if (t == 5) t5 = tj;
  });
  Eigen::Matrix3Xd rest = fit.rest;
  rest.row(1) *= 1.5;  // a fatter tube
  editRestPose(fit, rest);
  const auto after = reproduce(fit);
  for (int j = 0; j < rest.cols(); ++j) {
    const Affine34& m = t5[static_cast<std::size_t>(j)];
    EXPECT_LT((after[5].col(j) - (m.leftCols<3>() * rest.col(j) + m.col(3))).norm(), 1e-9);
  }
}

TEST(SkinEditing, RejectsBadEdits) {
  SkinTestData d;
  SkinFit fit = chainFit(SkinModel::Lbs, d);
  EXPECT_THROW(editPose(fit, -1, fit.rest), strata::InputError);
  EXPECT_THROW(editPose(fit, fit.poseCount(), fit.rest), strata::InputError);
  EXPECT_THROW(editPose(fit, 1, fit.rest.leftCols(3)), strata::InputError);
  EXPECT_THROW(editRestPose(fit, fit.rest.leftCols(3)), strata::InputError);
}
