// Deformation gradients (eq. 2.1-2.2), polar decomposition, rotation angles, degenerate
// faces, and the velocity / acceleration features.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "anim/deformation_gradient.h"
#include "anim/features.h"
#include "anim/mesh_animation.h"
#include "anim/procedural.h"
#include "core/error.h"

using namespace strata::anim;
using Eigen::Vector3d;

namespace {
const Vector3d A(0.1, 0.2, 0.3), B(1.3, 0.1, -0.2), C(0.4, 1.1, 0.5);
}

TEST(SegDeformation, IdentityAndTranslationGiveIdentity) {
  const DeformationGradient g =
      deformationGradient(A, B, C, A + Vector3d(5, 6, 7), B + Vector3d(5, 6, 7), C + Vector3d(5, 6, 7));
  ASSERT_EQ(g.status, FaceStatus::Ok);
  EXPECT_LT((g.X - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(rotationAngle(polarRotation(g.X)), 0.0, 1e-7);
}

TEST(SegDeformation, RigidRotationIsRecoveredExactly) {
  for (double deg : {1.0, 30.0, 90.0, 179.0}) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(deg * std::numbers::pi / 180, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    const Vector3d t(0.5, -1, 2);
    const DeformationGradient g = deformationGradient(A, B, C, R * A + t, R * B + t, R * C + t);
    ASSERT_EQ(g.status, FaceStatus::Ok);
    EXPECT_LT((g.X - R).norm(), 1e-9) << deg;  // the fourth vertex rotates with the face
    EXPECT_NEAR(rotationAngle(polarRotation(g.X)), deg * std::numbers::pi / 180, 1e-6) << deg;
  }
}

TEST(SegDeformation, PolarDecompositionSeparatesStretch) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vector3d::UnitY()).toRotationMatrix();
  Eigen::Matrix3d S;
  S << 2.0, 0.3, 0.0, 0.3, 1.5, 0.1, 0.0, 0.1, 0.8;  // symmetric positive definite
  const Eigen::Matrix3d Rp = polarRotation(R * S);
  EXPECT_LT((Rp - R).norm(), 1e-9);
  EXPECT_NEAR(rotationAngle(Rp), 0.7, 1e-9);
}

TEST(SegDeformation, ReflectionIsFixedToAProperRotation) {
  // A face mirrored through a plane (flipped): X has det < 0; R must still be a rotation.
  const Eigen::Matrix3d M = Eigen::Vector3d(1, 1, -1).asDiagonal();
  const Eigen::Matrix3d R = polarRotation(M);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_LT((R * R.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_TRUE(std::isfinite(rotationAngle(R)));
}

TEST(SegDeformation, RotationAngleClampsRoundingNeverNaN) {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity() * (1.0 + 1e-12);  // trace slightly over 3
  EXPECT_EQ(rotationAngle(R), 0.0);
  R = -Eigen::Matrix3d::Identity() * (1.0 + 1e-12);
  EXPECT_TRUE(std::isfinite(rotationAngle(R)));
  EXPECT_EQ(polarRotation(Eigen::Matrix3d::Constant(std::nan(""))), Eigen::Matrix3d::Identity());
}

// Issue 18, defect 11: acos((tr R - 1) / 2) loses half the digits near 0 (a rotation of
// 1e-9 rad read as ~2e-8, the identity as up to ~1.5e-8): small angles must keep their
// relative precision.
TEST(SegDeformation, SmallRotationAnglesKeepTheirPrecision) {
  for (double theta : {1e-12, 1e-9, 1e-6, 1e-3}) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(theta, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    EXPECT_NEAR(rotationAngle(R), theta, 1e-9 * theta) << theta;
  }
  const Eigen::Matrix3d nearPi =
      Eigen::AngleAxisd(std::numbers::pi - 1e-9, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_NEAR(rotationAngle(nearPi), std::numbers::pi - 1e-9, 1e-12);
}

TEST(SegDeformation, DegenerateFacesAreReportedNotNaN) {
  // Zero area (repeated vertex), collinear, and near-degenerate (sliver of relative
  // height 1e-13) reference triangles; a pose that collapses a good triangle.
  const Vector3d P(0, 0, 0), Q(1, 0, 0), S(2, 0, 0), T(0.5, 1e-13, 0);
  EXPECT_EQ(deformationGradient(P, P, Q, P, Q, C).status, FaceStatus::DegenerateReference);
  EXPECT_EQ(deformationGradient(P, Q, S, A, B, C).status, FaceStatus::DegenerateReference);
  EXPECT_EQ(deformationGradient(P, Q, T, A, B, C).status, FaceStatus::DegenerateReference);
  EXPECT_EQ(deformationGradient(A, B, C, P, Q, S).status, FaceStatus::DegeneratePose);
  EXPECT_EQ(deformationGradient(A, B, C, P, P, P).status, FaceStatus::DegeneratePose);
  const Vector3d big(1e300, 1e300, 0);
  EXPECT_NE(deformationGradient(A, B, C, big, -big, Vector3d(0, 1e300, 1e300)).status, FaceStatus::Ok);
  // Just above the threshold the gradient is finite.
  const Vector3d U(0.5, 1e-6, 0);
  const DeformationGradient ok = deformationGradient(P, Q, U, P, Q, U);
  EXPECT_EQ(ok.status, FaceStatus::Ok);
  EXPECT_TRUE(ok.X.allFinite());
}

TEST(SegDeformation, NearDegenerateFacesAboveTheThresholdStayAccurate) {
  // A sliver of relative height 1e-6 (well above the 1e-8 threshold), rotated rigidly with
  // pose coordinates rounded to float precision as in OBJ files: the angle stays close.
  const Vector3d P(0.2, 0.1, 0.0), Q(1.2, 0.1, 0.0), S(0.7, 0.1 + 1e-6, 0.0);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.4, Vector3d(0.3, -1, 0.2).normalized()).toRotationMatrix();
  const auto f = [](const Vector3d& x) { return Vector3d(x.cast<float>().cast<double>()); };
  const DeformationGradient g = deformationGradient(P, Q, S, f(R * P), f(R * Q), f(R * S));
  ASSERT_EQ(g.status, FaceStatus::Ok);
  EXPECT_TRUE(g.X.allFinite());
  EXPECT_NEAR(rotationAngle(polarRotation(g.X)), 0.4, 0.05);
}

TEST(SegDeformation, VertexAnglesSkipDegenerateFacesAndStayFinite) {
  // Two good triangles and one degenerate (vertex 4 repeated), plus a vertex (5) whose only
  // face is degenerate: it borrows its neighbours' mean.
  Eigen::Matrix3Xd rest(3, 6);
  rest << 0, 1, 0, 1, 1, 2,  //
      0, 0, 1, 1, 1, 1,      //
      0, 0, 0, 0, 0, 0;
  Eigen::Matrix3Xi faces(3, 3);
  faces << 0, 1, 3,  //
      1, 3, 4,       //
      2, 2, 5;
  // Face 2 = (3, 4, 5) with 3 and 4 at the same point: degenerate in the reference.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.5, Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3Xd pose = R * rest;
  std::vector<bool> valid;
  const Eigen::VectorXd tf = faceRotationAngles(faces, rest, pose, &valid);
  EXPECT_TRUE(valid[0]);
  EXPECT_TRUE(valid[1]);
  EXPECT_FALSE(valid[2]);
  EXPECT_NEAR(tf[0], 0.5, 1e-9);
  const Eigen::VectorXd tv = vertexRotationAngles(faces, rest, pose);
  ASSERT_TRUE(tv.allFinite());
  EXPECT_NEAR(tv[0], 0.5, 1e-9);
  EXPECT_NEAR(tv[4], 0.5, 1e-9);  // only in the degenerate face: borrowed from vertex 3
  EXPECT_NEAR(tv[5], 0.5, 1e-9);  // likewise
}

TEST(SegDeformation, ChainFacesCarryTheirBoneAngle) {
  const ProceduralAnimation c = makeCylinderChain(3);
  for (int p = 0; p < c.anim.poseCount(); ++p) {
    const Eigen::VectorXd tf = faceRotationAngles(c.anim.faces, c.anim.rest, c.anim.poses[static_cast<std::size_t>(p)]);
    for (int f = 0; f < c.anim.faceCount(); ++f) {
      const int b0 = c.vertexBone[static_cast<std::size_t>(c.anim.faces(0, f))];
      if (b0 != c.vertexBone[static_cast<std::size_t>(c.anim.faces(1, f))] ||
          b0 != c.vertexBone[static_cast<std::size_t>(c.anim.faces(2, f))])
        continue;  // a stretched face across a joint
      const double expected =
          Eigen::AngleAxisd(c.boneTransforms[static_cast<std::size_t>(p)][static_cast<std::size_t>(b0)].rotation())
              .angle();
      EXPECT_NEAR(tf[f], expected, 1e-7);
    }
  }
}

TEST(SegDeformation, VelocityAndAccelerationFeatures) {
  MeshAnimation a;
  a.rest = Eigen::Matrix3Xd::Zero(3, 3);
  a.rest(0, 1) = 1;
  a.rest(1, 2) = 1;
  a.faces = Eigen::Matrix3Xi(3, 1);
  a.faces << 0, 1, 2;
  for (int p = 0; p < 4; ++p) {  // x = rest + (p+1)^2 * (1, 0, 0): velocity 2p+1, acceleration 2
    Eigen::Matrix3Xd x = a.rest;
    x.row(0).array() += (p + 1.0) * (p + 1.0);
    a.poses.push_back(x);
  }
  const FeatureSequence v = computeFeature(a, {FeatureKind::Velocity});
  const FeatureSequence acc = computeFeature(a, {FeatureKind::Acceleration});
  const FeatureSequence rot = computeFeature(a, {FeatureKind::RotationAngle});
  ASSERT_EQ(v.size(), 4u);
  for (int p = 0; p < 4; ++p) {
    EXPECT_NEAR(v[static_cast<std::size_t>(p)][0], 2.0 * p + 1.0, 1e-12);
    EXPECT_NEAR(rot[static_cast<std::size_t>(p)].norm(), 0.0, 1e-7);  // pure translation
  }
  EXPECT_NEAR(acc[1][2], 2.0, 1e-12);
  EXPECT_NEAR(acc[2][0], 2.0, 1e-12);
  EXPECT_NEAR(meanFeature(v)[0], 4.0, 1e-12);
  EXPECT_THROW(parseFeatureKind("speed"), strata::InputError);
  EXPECT_THROW(meanFeature({}), strata::InputError);
}

TEST(SegDeformation, PreviousPoseReferenceMeasuresIncrementalRotation) {
  const ProceduralAnimation c = makeCylinderChain(2);
  FeatureOptions o;
  o.reference = ReferencePose::Previous;
  const FeatureSequence rel = computeFeature(c.anim, o);
  const FeatureSequence abs = computeFeature(c.anim, {});
  EXPECT_LT((rel[0] - abs[0]).norm(), 1e-9);  // pose 0's previous is the rest pose
  EXPECT_GT((rel[3] - abs[3]).norm(), 1e-3);
}
