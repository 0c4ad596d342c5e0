#include "anim/skinning.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/SVD>

#include "core/error.h"

namespace strata::anim {

void SkinWeights::resize(int vertices, int bones) {
  boneCount = bones;
  bone.setZero(kMaxInfluences, vertices);
  weight.setZero(kMaxInfluences, vertices);
}

int SkinWeights::dominantSlot(int v) const {
  int best = 0;
  for (int s = 1; s < kMaxInfluences; ++s)
    if (weight(s, v) > weight(best, v)) best = s;
  return best;
}

Eigen::MatrixXd SkinWeights::dense() const {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(boneCount, vertexCount());
  for (int v = 0; v < vertexCount(); ++v)
    for (int s = 0; s < kMaxInfluences; ++s)
      if (weight(s, v) != 0.0) d(bone(s, v), v) += weight(s, v);
  return d;
}

SkinWeights SkinWeights::fromDense(const Eigen::MatrixXd& d) {
  SkinWeights w;
  const int nb = static_cast<int>(d.rows());
  w.resize(static_cast<int>(d.cols()), nb);
  std::vector<int> order(static_cast<std::size_t>(nb));
  for (int v = 0; v < w.vertexCount(); ++v) {
    std::iota(order.begin(), order.end(), 0);
    const int keep = std::min(nb, kMaxInfluences);
    std::partial_sort(order.begin(), order.begin() + keep, order.end(),
                      [&](int a, int b) { return d(a, v) > d(b, v); });
    double sum = 0;
    for (int s = 0; s < keep; ++s) sum += std::max(0.0, d(order[static_cast<std::size_t>(s)], v));
    for (int s = 0; s < keep; ++s) {
      const int b = order[static_cast<std::size_t>(s)];
      w.bone(s, v) = b;
      w.weight(s, v) = sum > 0 ? std::max(0.0, d(b, v)) / sum : (s == 0 ? 1.0 : 0.0);
    }
  }
  return w;
}

void validateWeights(const SkinWeights& w, int expectedVertices, const std::string& source) {
  if (w.vertexCount() != expectedVertices)
    throw InputError(source, "weights cover " + std::to_string(w.vertexCount()) + " vertices, the mesh has " +
                                 std::to_string(expectedVertices));
  if (w.boneCount <= 0) throw InputError(source, "weights have no bones");
  for (int v = 0; v < w.vertexCount(); ++v) {
    double sum = 0;
    for (int s = 0; s < kMaxInfluences; ++s) {
      const double x = w.weight(s, v);
      if (!std::isfinite(x) || x < 0)
        throw InputError(source, "vertex " + std::to_string(v) + " has a negative or non-finite weight");
      if (x > 0 && (w.bone(s, v) < 0 || w.bone(s, v) >= w.boneCount))
        throw InputError(source, "vertex " + std::to_string(v) + " names bone " + std::to_string(w.bone(s, v)) +
                                     " of " + std::to_string(w.boneCount));
      sum += x;
    }
    if (std::abs(sum - 1.0) > 1e-6)
      throw InputError(
          source, "weights of vertex " + std::to_string(v) + " sum to " + std::to_string(sum) + ", not 1 (not convex)");
  }
}

Affine34 nearestRigid(const Affine34& m) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m.leftCols<3>(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d u = svd.matrixU();
  if ((u * svd.matrixV().transpose()).determinant() < 0) u.col(2) *= -1.0;  // no reflections
  Affine34 r;
  r.leftCols<3>() = u * svd.matrixV().transpose();
  r.col(3) = m.col(3);
  return r;
}

Affine34 blendMatrix(const SkinWeights& w, int v, const BonePose& bones) {
  Affine34 t = Affine34::Zero();
  for (int s = 0; s < kMaxInfluences; ++s)
    if (w.weight(s, v) != 0.0) t += w.weight(s, v) * bones[static_cast<std::size_t>(w.bone(s, v))];
  return t;
}

DualQuat blendDualQuat(const SkinWeights& w, int v, const DualQuatPose& bones) {
  DualQuat q[kMaxInfluences];
  double wt[kMaxInfluences];
  // The dominant influence goes first: it is the antipodality pivot.
  const int d = w.dominantSlot(v);
  int n = 0;
  for (int k = 0; k < kMaxInfluences; ++k) {
    const int s = (k == 0) ? d : (k <= d ? k - 1 : k);
    if (w.weight(s, v) == 0.0) continue;
    q[n] = bones[static_cast<std::size_t>(w.bone(s, v))];
    wt[n++] = w.weight(s, v);
  }
  return blendDualQuats(q, wt, n);
}

Eigen::Matrix3Xd skinLbs(const Eigen::Matrix3Xd& rest, const SkinWeights& w, const BonePose& bones) {
  Eigen::Matrix3Xd out(3, rest.cols());
  for (Eigen::Index v = 0; v < rest.cols(); ++v) {
    const Affine34 t = blendMatrix(w, static_cast<int>(v), bones);
    out.col(v) = t.leftCols<3>() * rest.col(v) + t.col(3);
  }
  return out;
}

Eigen::Matrix3Xd skinDqs(const Eigen::Matrix3Xd& rest, const SkinWeights& w, const DualQuatPose& bones) {
  Eigen::Matrix3Xd out(3, rest.cols());
  for (Eigen::Index v = 0; v < rest.cols(); ++v)
    out.col(v) = blendDualQuat(w, static_cast<int>(v), bones).transformPoint(rest.col(v));
  return out;
}

Eigen::Matrix3Xd skinRigid(const Eigen::Matrix3Xd& rest, const SkinWeights& w, const BonePose& bones) {
  Eigen::Matrix3Xd out(3, rest.cols());
  for (Eigen::Index v = 0; v < rest.cols(); ++v) {
    const Affine34& m = bones[static_cast<std::size_t>(w.bone(w.dominantSlot(static_cast<int>(v)), v))];
    out.col(v) = m.leftCols<3>() * rest.col(v) + m.col(3);
  }
  return out;
}

DualQuatPose toDualQuats(const BonePose& rigidBones) {
  DualQuatPose q;
  q.reserve(rigidBones.size());
  for (const auto& m : rigidBones) q.push_back(DualQuat::fromMatrix(nearestRigid(m)));
  return q;
}

GpuInfluences packInfluences(const SkinWeights& w) {
  GpuInfluences g;
  g.bone.resize(static_cast<std::size_t>(4 * w.vertexCount()));
  g.weight.resize(g.bone.size());
  // The dominant influence goes to slot 0: the shader's DQS antipodality pivot.
  for (int v = 0; v < w.vertexCount(); ++v) {
    const int d = w.dominantSlot(v);
    for (int k = 0; k < kMaxInfluences; ++k) {
      const int s = (k == 0) ? d : (k <= d ? k - 1 : k);
      g.bone[static_cast<std::size_t>(4 * v + k)] = static_cast<std::uint32_t>(w.bone(s, v));
      g.weight[static_cast<std::size_t>(4 * v + k)] = static_cast<float>(w.weight(s, v));
    }
  }
  return g;
}

std::vector<float> packBoneMatrices(const BonePose& bones) {
  std::vector<float> out;
  out.reserve(12 * bones.size());
  for (const auto& m : bones)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) out.push_back(static_cast<float>(m(r, c)));
  return out;
}

std::vector<float> packDualQuats(const DualQuatPose& bones) {
  std::vector<float> out;
  out.reserve(8 * bones.size());
  for (const auto& q : bones) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<float>(q.real.coeffs()[i]));  // x y z w
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<float>(q.dual.coeffs()[i]));
  }
  return out;
}

std::vector<float> skinPackedLbs(const std::vector<float>& rest, const GpuInfluences& inf,
                                 const std::vector<float>& m) {
  const std::size_t n = rest.size() / 3;
  std::vector<float> out(rest.size());
  for (std::size_t v = 0; v < n; ++v) {
    float blended[12] = {};
    for (std::size_t s = 0; s < 4; ++s) {
      const float wt = inf.weight[4 * v + s];
      const std::size_t b = inf.bone[4 * v + s];
      for (std::size_t i = 0; i < 12; ++i) blended[i] += wt * m[12 * b + i];
    }
    for (std::size_t r = 0; r < 3; ++r)
      out[3 * v + r] = blended[4 * r] * rest[3 * v] + blended[4 * r + 1] * rest[3 * v + 1] +
                       blended[4 * r + 2] * rest[3 * v + 2] + blended[4 * r + 3];
  }
  return out;
}

std::vector<float> skinPackedDqs(const std::vector<float>& rest, const GpuInfluences& inf,
                                 const std::vector<float>& q) {
  const std::size_t n = rest.size() / 3;
  std::vector<float> out(rest.size());
  for (std::size_t v = 0; v < n; ++v) {
    // Pivot: slot 0's bone (packInfluences keeps the producer's slot order; a shader does the same).
    float r[4] = {}, d[4] = {};
    const std::size_t b0 = inf.bone[4 * v];
    for (std::size_t s = 0; s < 4; ++s) {
      float wt = inf.weight[4 * v + s];
      const std::size_t b = inf.bone[4 * v + s];
      float dot = 0;
      for (std::size_t i = 0; i < 4; ++i) dot += q[8 * b0 + i] * q[8 * b + i];
      if (dot < 0) wt = -wt;
      for (std::size_t i = 0; i < 4; ++i) {
        r[i] += wt * q[8 * b + i];
        d[i] += wt * q[8 * b + 4 + i];
      }
    }
    const float len = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
    for (float& x : r) x /= len;
    for (float& x : d) x /= len;
    // x' = x + 2 r.xyz x (r.xyz x x + r.w x) + 2 (r.w d.xyz - d.w r.xyz + r.xyz x d.xyz)
    const Eigen::Vector3f rv(r[0], r[1], r[2]), dv(d[0], d[1], d[2]);
    const Eigen::Vector3f x(rest[3 * v], rest[3 * v + 1], rest[3 * v + 2]);
    const Eigen::Vector3f p =
        x + 2.0f * rv.cross(rv.cross(x) + r[3] * x) + 2.0f * (r[3] * dv - d[3] * rv + rv.cross(dv));
    for (int i = 0; i < 3; ++i) out[3 * v + static_cast<std::size_t>(i)] = p[i];
  }
  return out;
}

}  // namespace strata::anim
