#include "anim/skin_error.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace strata::anim {

BoundingSphere boundingSphere(const Eigen::Matrix3Xd& p) {
  BoundingSphere s;
  if (p.cols() == 0) return s;
  s.center = 0.5 * (p.rowwise().minCoeff() + p.rowwise().maxCoeff());
  s.radius = (p.colwise() - s.center).colwise().norm().maxCoeff();
  return s;
}

SkinError skinError(const Eigen::Matrix3Xd& rest, const std::vector<Eigen::Matrix3Xd>& a,
                    const std::vector<Eigen::Matrix3Xd>& b) {
  if (a.size() != b.size() || a.empty())
    throw InputError("skin error",
                     "original has " + std::to_string(a.size()) + " poses, approximation " + std::to_string(b.size()));
  const BoundingSphere sphere = boundingSphere(rest);
  const double scale = sphere.radius > 0 ? 1.0 / sphere.radius : 1.0;
  const Eigen::Index n = rest.cols();
  double diff2 = 0, spread2 = 0, maxv = 0;
  for (std::size_t t = 0; t < a.size(); ++t) {
    if (a[t].cols() != n || b[t].cols() != n)
      throw InputError("skin error", "pose " + std::to_string(t) + " vertex count differs from the rest pose");
    const Eigen::Matrix3Xd d = (a[t] - b[t]) * scale;
    diff2 += d.squaredNorm();
    maxv = std::max(maxv, d.colwise().norm().maxCoeff());
    const Eigen::Vector3d mean = a[t].rowwise().mean();
    spread2 += ((a[t].colwise() - mean) * scale).squaredNorm();
  }
  SkinError e;
  const double k = static_cast<double>(a.size());
  e.erms = 1000.0 * std::sqrt(diff2) / std::sqrt(3.0 * static_cast<double>(n) * k);
  e.distortion = spread2 > 0 ? 100.0 * std::sqrt(diff2 / spread2) : 0.0;
  e.maxVertex = maxv;
  return e;
}

}  // namespace strata::anim
