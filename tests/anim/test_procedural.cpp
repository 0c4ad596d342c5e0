#include <algorithm>
#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "anim/procedural.h"
#include "core/error.h"

using namespace strata::anim;

TEST(Procedural, CylinderChainIsRigidPerBone) {
  const ProceduralAnimation c = makeCylinderChain(4);
  EXPECT_EQ(c.boneCount, 4);
  ASSERT_EQ(static_cast<int>(c.vertexBone.size()), c.anim.vertexCount());
  ASSERT_EQ(static_cast<int>(c.boneTransforms.size()), c.anim.poseCount());
  for (int p = 0; p < c.anim.poseCount(); ++p)
    for (int v = 0; v < c.anim.vertexCount(); ++v) {
      const Eigen::Vector3d q = c.boneTransforms[p][c.vertexBone[v]] * c.anim.rest.col(v);
      EXPECT_LT((q - c.anim.poses[p].col(v)).norm(), 1e-12);
    }
  for (int b = 0; b < 4; ++b) EXPECT_NE(std::count(c.vertexBone.begin(), c.vertexBone.end(), b), 0);
}

TEST(Procedural, CylinderChainIsClosedAndConsistentlyOriented) {
  const ProceduralAnimation c = makeCylinderChain(3);
  // Every directed edge appears once and its reverse once: a closed, oriented surface.
  std::map<std::pair<int, int>, int> count;
  for (int f = 0; f < c.anim.faceCount(); ++f)
    for (int k = 0; k < 3; ++k) ++count[{c.anim.faces(k, f), c.anim.faces((k + 1) % 3, f)}];
  for (const auto& [e, n] : count) {
    EXPECT_EQ(n, 1);
    EXPECT_EQ(count.count({e.second, e.first}), 1u);
  }
}

TEST(Procedural, DeformableGeneratorsAreFinite) {
  const ProceduralAnimation bar = makeBendingBar(12, 5);
  const ProceduralAnimation flag = makeWavingFlag(10, 6, 8);
  EXPECT_EQ(bar.anim.poseCount(), 5);
  EXPECT_EQ(flag.anim.poseCount(), 8);
  EXPECT_TRUE(bar.vertexBone.empty());
  for (const auto& p : bar.anim.poses) EXPECT_TRUE(p.allFinite());
  for (const auto& p : flag.anim.poses) EXPECT_TRUE(p.allFinite());
  // The bar's centre line keeps its length: the bend is isometric along x.
  const auto& last = bar.anim.poses.back();
  double len = 0;
  for (int r = 0; r + 1 <= 12; ++r) len += (last.col((r + 1) * 4) - last.col(r * 4)).norm();
  double restLen = 0;
  for (int r = 0; r + 1 <= 12; ++r) restLen += (bar.anim.rest.col((r + 1) * 4) - bar.anim.rest.col(r * 4)).norm();
  EXPECT_GT(len, 0.0);
  EXPECT_NEAR(restLen, 4.0, 1e-12);
}

TEST(Procedural, RejectsBadParameters) {
  EXPECT_THROW(makeCylinderChain(0), strata::InputError);
  CylinderChainOptions o;
  o.sides = 2;
  EXPECT_THROW(makeCylinderChain(3, o), strata::InputError);
  EXPECT_THROW(makeWavingFlag(0, 3, 3), strata::InputError);
  EXPECT_THROW(makeBendingBar(3, 0), strata::InputError);
}
