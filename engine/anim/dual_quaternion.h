// Unit dual quaternions for rigid transforms (thesis 2.3.3, Kavan et al. [68]).
// q = real + eps * dual; a rigid transform x -> R x + t has real = rotation quaternion r
// and dual = 0.5 * (0, t) * r. Dual quaternion linear blending (DLB) is the weighted sum
// of the bones' dual quaternions followed by normalisation (the blend inside eq. 2.5).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace strata::anim {

using Affine34 = Eigen::Matrix<double, 3, 4>;  // [N | t]: x -> N x + t (eq. 2.3's matrix, last row implied)

struct DualQuat {
  Eigen::Quaterniond real{1, 0, 0, 0};
  Eigen::Quaterniond dual{0, 0, 0, 0};

  static DualQuat identity() { return {}; }
  /// From a rotation (orthonormal, det +1) and a translation.
  static DualQuat fromRigid(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation);
  /// From [R | t]; R must be a rotation (callers project affine matrices first).
  static DualQuat fromMatrix(const Affine34& m) { return fromRigid(m.leftCols<3>(), m.col(3)); }

  Eigen::Matrix3d rotation() const { return real.normalized().toRotationMatrix(); }
  Eigen::Vector3d translation() const;
  Affine34 toMatrix() const;
  /// R x + t for a unit dual quaternion (the sandwich q v q^-bar of eq. 2.5 in closed form).
  Eigen::Vector3d transformPoint(const Eigen::Vector3d& x) const;
  /// Composition: (a * b) applies b first, then a.
  DualQuat operator*(const DualQuat& b) const;
  /// Divides both parts by |real| (and removes the part of dual not orthogonal to real),
  /// so products of many unit dual quaternions stay unit (long p2p chains, eq. 4.10).
  DualQuat normalized() const;
};

/// DLB of up to 4 influences: sum_b w_b q_b with each q_b sign-flipped into the hemisphere
/// of the first influence (q and -q are the same transform: antipodality), normalised.
/// Weights need not be normalised; a zero blend returns the identity.
DualQuat blendDualQuats(const DualQuat* q, const double* w, int count);

}  // namespace strata::anim
