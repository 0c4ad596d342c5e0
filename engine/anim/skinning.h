// Skinning models of thesis 2.3: rigid (2.3.1), linear blend (eq. 2.3/2.4) and dual
// quaternion (eq. 2.5) skinning, CPU reference implementations with up to 4 convex
// influences per vertex. The data layout is the one a GLSL compute pass mirrors
// (SKINNING.md, "GPU layout"): per vertex 4 bone indices + 4 weights, per frame per bone
// a 3x4 row-major matrix (12 floats) or a dual quaternion (8 floats).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "anim/dual_quaternion.h"

namespace strata::anim {

constexpr int kMaxInfluences = 4;

/// Vertex binding (thesis 2.3, item 3): per vertex kMaxInfluences bone indices and
/// weights. Unused slots have weight 0 (their index is 0). Weights of a vertex are convex.
struct SkinWeights {
  int boneCount = 0;
  Eigen::Matrix<int, kMaxInfluences, Eigen::Dynamic> bone;       // 4 x V
  Eigen::Matrix<double, kMaxInfluences, Eigen::Dynamic> weight;  // 4 x V

  int vertexCount() const { return static_cast<int>(bone.cols()); }
  void resize(int vertices, int bones);
  /// The slot of the largest weight (the rigid skinning driver of 2.3.1).
  int dominantSlot(int vertex) const;
  /// Dense B x V weight matrix (tests, diagnostics).
  Eigen::MatrixXd dense() const;
  /// From a dense B x V matrix: keeps the 4 largest weights per vertex, renormalised.
  static SkinWeights fromDense(const Eigen::MatrixXd& w);
};

/// Throws InputError(source, ...) unless: bone indices in [0, boneCount), weights finite,
/// non-negative and summing to 1 (within 1e-6), vertex count == expectedVertices.
void validateWeights(const SkinWeights& w, int expectedVertices, const std::string& source);

/// Bone transforms of one frame.
using BonePose = std::vector<Affine34>;
using DualQuatPose = std::vector<DualQuat>;

/// Projects an affine [N | t] onto the nearest rigid transform (polar part of N by SVD,
/// reflection removed by flipping the smallest singular direction).
Affine34 nearestRigid(const Affine34& m);

/// Eq. 2.4: v_j^t = (sum_b w_bj M_b^t) v_j^0.
Eigen::Matrix3Xd skinLbs(const Eigen::Matrix3Xd& rest, const SkinWeights& w, const BonePose& bones);
/// Eq. 2.5 with DLB (blendDualQuats) per vertex.
Eigen::Matrix3Xd skinDqs(const Eigen::Matrix3Xd& rest, const SkinWeights& w, const DualQuatPose& bones);
/// 2.3.1: each vertex follows its dominant bone only.
Eigen::Matrix3Xd skinRigid(const Eigen::Matrix3Xd& rest, const SkinWeights& w, const BonePose& bones);

/// Per-vertex blended matrix T_j = sum_b w_bj M_b (eq. 4.2).
Affine34 blendMatrix(const SkinWeights& w, int vertex, const BonePose& bones);
DualQuat blendDualQuat(const SkinWeights& w, int vertex, const DualQuatPose& bones);

DualQuatPose toDualQuats(const BonePose& rigidBones);

// --- GPU layout (float arrays a GLSL std430 compute shader reads directly) ---------------
struct GpuInfluences {
  std::vector<std::uint32_t> bone;  // 4 per vertex (uvec4)
  std::vector<float> weight;        // 4 per vertex (vec4)
};
GpuInfluences packInfluences(const SkinWeights& w);
/// 12 floats per bone: rows of [N | t] (three vec4: x' = dot(row_i, vec4(x, 1))).
std::vector<float> packBoneMatrices(const BonePose& bones);
/// 8 floats per bone: real (x, y, z, w), dual (x, y, z, w).
std::vector<float> packDualQuats(const DualQuatPose& bones);
/// The float reference of what the GPU pass computes from the packed arrays (LBS or DQS).
std::vector<float> skinPackedLbs(const std::vector<float>& restXyz, const GpuInfluences& inf,
                                 const std::vector<float>& boneMatrices);
std::vector<float> skinPackedDqs(const std::vector<float>& restXyz, const GpuInfluences& inf,
                                 const std::vector<float>& dualQuats);

}  // namespace strata::anim
