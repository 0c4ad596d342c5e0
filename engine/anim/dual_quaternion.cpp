#include "anim/dual_quaternion.h"

#include <cmath>

namespace strata::anim {
namespace {
Eigen::Quaterniond add(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double s) {
  return Eigen::Quaterniond(a.coeffs() + s * b.coeffs());
}
}  // namespace

DualQuat DualQuat::fromRigid(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation) {
  DualQuat q;
  q.real = Eigen::Quaterniond(rotation).normalized();
  const Eigen::Quaterniond t(0, translation.x(), translation.y(), translation.z());
  q.dual = Eigen::Quaterniond((t * q.real).coeffs() * 0.5);
  return q;
}

Eigen::Vector3d DualQuat::translation() const {
  // t = 2 * dual * conj(real) for a unit dual quaternion.
  const Eigen::Quaterniond t = dual * real.conjugate();
  return 2.0 * t.vec();
}

Affine34 DualQuat::toMatrix() const {
  Affine34 m;
  m.leftCols<3>() = rotation();
  m.col(3) = translation();
  return m;
}

Eigen::Vector3d DualQuat::transformPoint(const Eigen::Vector3d& x) const { return real * x + translation(); }

DualQuat DualQuat::operator*(const DualQuat& b) const {
  DualQuat r;
  r.real = real * b.real;
  r.dual = add(real * b.dual, dual * b.real, 1.0);
  return r;
}

DualQuat DualQuat::normalized() const {
  const double n = real.norm();
  if (!(n > 1e-300)) return identity();
  DualQuat r;
  r.real = Eigen::Quaterniond(real.coeffs() / n);
  Eigen::Quaterniond d(dual.coeffs() / n);
  // Unit condition <real, dual> = 0: project the dual part.
  d = add(d, r.real, -r.real.coeffs().dot(d.coeffs()));
  r.dual = d;
  return r;
}

DualQuat blendDualQuats(const DualQuat* q, const double* w, int count) {
  Eigen::Vector4d br = Eigen::Vector4d::Zero(), bd = Eigen::Vector4d::Zero();
  const Eigen::Vector4d pivot = count > 0 ? q[0].real.coeffs() : Eigen::Vector4d(0, 0, 0, 1);
  for (int i = 0; i < count; ++i) {
    if (w[i] == 0.0) continue;
    const double s = pivot.dot(q[i].real.coeffs()) < 0.0 ? -w[i] : w[i];
    br += s * q[i].real.coeffs();
    bd += s * q[i].dual.coeffs();
  }
  DualQuat r;
  r.real.coeffs() = br;
  r.dual.coeffs() = bd;
  return r.normalized();
}

}  // namespace strata::anim
