#include "anim/deformation_gradient.h"

#include <algorithm>
#include <limits>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

namespace strata::anim {

namespace {
bool degenerate(const Eigen::Vector3d& e1, const Eigen::Vector3d& e2, const Eigen::Vector3d& n, double relEps) {
  const double longest = std::max({e1.squaredNorm(), e2.squaredNorm(), (e2 - e1).squaredNorm()});
  const double nn = n.norm();
  if (!std::isfinite(nn) || !std::isfinite(longest)) return true;
  return !(nn > relEps * longest) || longest == 0.0;
}
}  // namespace

bool fourthVertex(const Eigen::Vector3d& v1, const Eigen::Vector3d& v2, const Eigen::Vector3d& v3, Eigen::Vector3d& v4,
                  double relEps) {
  const Eigen::Vector3d e1 = v2 - v1, e2 = v3 - v1, n = e1.cross(e2);
  if (degenerate(e1, e2, n, relEps)) return false;
  v4 = v1 + n / std::sqrt(n.norm());
  return true;
}

DeformationGradient deformationGradient(const Eigen::Vector3d& r1, const Eigen::Vector3d& r2,
                                        const Eigen::Vector3d& r3, const Eigen::Vector3d& d1,
                                        const Eigen::Vector3d& d2, const Eigen::Vector3d& d3, double relEps) {
  DeformationGradient g;
  Eigen::Vector3d r4, d4;
  if (!fourthVertex(r1, r2, r3, r4, relEps)) {
    g.status = FaceStatus::DegenerateReference;
    return g;
  }
  if (!fourthVertex(d1, d2, d3, d4, relEps)) {
    g.status = FaceStatus::DegeneratePose;
    return g;
  }
  Eigen::Matrix3d Vr, Vd;  // eq. 2.1: X_f Vr = Vd
  Vr << r2 - r1, r3 - r1, r4 - r1;
  Vd << d2 - d1, d3 - d1, d4 - d1;
  // Vr is invertible: its third column is orthogonal to the first two, which are
  // independent (non-degenerate reference). Eq. 2.2.
  Eigen::FullPivLU<Eigen::Matrix3d> lu(Vr);
  if (!lu.isInvertible()) {
    g.status = FaceStatus::DegenerateReference;
    return g;
  }
  g.X = Vd * lu.inverse();
  if (!g.X.allFinite()) {
    g.X.setIdentity();
    g.status = FaceStatus::DegeneratePose;
  }
  return g;
}

Eigen::Matrix3d polarRotation(const Eigen::Matrix3d& X) {
  if (!X.allFinite()) return Eigen::Matrix3d::Identity();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(X, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  const Eigen::Matrix3d V = svd.matrixV();
  if ((U * V.transpose()).determinant() < 0.0) U.col(2) = -U.col(2);  // singular values sorted: col 2 is smallest
  return U * V.transpose();
}

double rotationAngle(const Eigen::Matrix3d& R) {
  const double c = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
  return std::isfinite(c) ? std::acos(c) : 0.0;
}

Eigen::VectorXd faceRotationAngles(const Eigen::Matrix3Xi& faces, const Eigen::Matrix3Xd& reference,
                                   const Eigen::Matrix3Xd& pose, std::vector<bool>* valid) {
  Eigen::VectorXd theta(faces.cols());
  if (valid) valid->assign(static_cast<std::size_t>(faces.cols()), false);
  for (Eigen::Index f = 0; f < faces.cols(); ++f) {
    const int a = faces(0, f), b = faces(1, f), c = faces(2, f);
    const DeformationGradient g =
        deformationGradient(reference.col(a), reference.col(b), reference.col(c), pose.col(a), pose.col(b), pose.col(c));
    if (g.status != FaceStatus::Ok) {
      theta[f] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    theta[f] = rotationAngle(polarRotation(g.X));
    if (valid) (*valid)[static_cast<std::size_t>(f)] = true;
  }
  return theta;
}

Eigen::VectorXd vertexRotationAngles(const Eigen::Matrix3Xi& faces, const Eigen::Matrix3Xd& reference,
                                     const Eigen::Matrix3Xd& pose) {
  std::vector<bool> valid;
  const Eigen::VectorXd tf = faceRotationAngles(faces, reference, pose, &valid);
  const Eigen::Index V = reference.cols();
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(V);
  Eigen::VectorXi count = Eigen::VectorXi::Zero(V);
  for (Eigen::Index f = 0; f < faces.cols(); ++f) {
    if (!valid[static_cast<std::size_t>(f)]) continue;
    for (int c = 0; c < 3; ++c) {
      sum[faces(c, f)] += tf[f];
      ++count[faces(c, f)];
    }
  }
  Eigen::VectorXd tv(V);
  bool orphans = false;
  for (Eigen::Index v = 0; v < V; ++v) {
    if (count[v] > 0) tv[v] = sum[v] / count[v];
    else {
      tv[v] = std::numeric_limits<double>::quiet_NaN();
      orphans = true;
    }
  }
  if (orphans) {
    // A vertex whose faces are all degenerate borrows from face-neighbours that have a
    // value (one sweep), else 0.
    Eigen::VectorXd nsum = Eigen::VectorXd::Zero(V);
    Eigen::VectorXi ncount = Eigen::VectorXi::Zero(V);
    for (Eigen::Index f = 0; f < faces.cols(); ++f)
      for (int c = 0; c < 3; ++c)
        for (int d = 0; d < 3; ++d) {
          const int v = faces(c, f), w = faces(d, f);
          if (v != w && count[v] == 0 && count[w] > 0) {
            nsum[v] += tv[w];
            ++ncount[v];
          }
        }
    for (Eigen::Index v = 0; v < V; ++v)
      if (count[v] == 0) tv[v] = ncount[v] > 0 ? nsum[v] / ncount[v] : 0.0;
  }
  return tv;
}

}  // namespace strata::anim
