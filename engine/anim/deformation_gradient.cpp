#include "anim/deformation_gradient.h"

#include <algorithm>
#include <cmath>
#include <limits>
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

namespace {
// [v2-v1 v3-v1 v4-v1] of eq. 2.1; false for a degenerate triangle.
bool frame(const Eigen::Vector3d& v1, const Eigen::Vector3d& v2, const Eigen::Vector3d& v3, double relEps,
           Eigen::Matrix3d& m) {
  Eigen::Vector3d v4;
  if (!fourthVertex(v1, v2, v3, v4, relEps)) return false;
  m << v2 - v1, v3 - v1, v4 - v1;
  return true;
}

// The inverse of a reference frame. The frame is invertible: its third column is orthogonal
// to the first two, which are independent (non-degenerate triangle); the check guards the
// rounding of extreme inputs.
bool invertFrame(const Eigen::Matrix3d& m, Eigen::Matrix3d& inv) {
  bool ok = false;
  double det = 0;
  m.computeInverseAndDetWithCheck(inv, det, ok, 0.0);
  return ok && inv.allFinite();
}

DeformationGradient gradientFromInverse(const Eigen::Matrix3d& inverse, const Eigen::Vector3d& d1,
                                        const Eigen::Vector3d& d2, const Eigen::Vector3d& d3, double relEps) {
  DeformationGradient g;
  Eigen::Matrix3d Vd;
  if (!frame(d1, d2, d3, relEps, Vd)) {
    g.status = FaceStatus::DegeneratePose;
    return g;
  }
  g.X = Vd * inverse;  // eq. 2.2
  if (!g.X.allFinite()) {
    g.X.setIdentity();
    g.status = FaceStatus::DegeneratePose;
  }
  return g;
}
}  // namespace

DeformationGradient deformationGradient(const Eigen::Vector3d& r1, const Eigen::Vector3d& r2, const Eigen::Vector3d& r3,
                                        const Eigen::Vector3d& d1, const Eigen::Vector3d& d2, const Eigen::Vector3d& d3,
                                        double relEps) {
  Eigen::Matrix3d Vr, inv;
  if (!frame(r1, r2, r3, relEps, Vr) || !invertFrame(Vr, inv)) {
    DeformationGradient g;
    g.status = FaceStatus::DegenerateReference;
    return g;
  }
  return gradientFromInverse(inv, d1, d2, d3, relEps);
}

ReferenceFrames referenceFrames(const Eigen::Matrix3Xi& faces, const Eigen::Matrix3Xd& reference, double relEps) {
  ReferenceFrames r;
  r.inverse.assign(static_cast<std::size_t>(faces.cols()), Eigen::Matrix3d::Identity());
  r.status.assign(static_cast<std::size_t>(faces.cols()), FaceStatus::DegenerateReference);
  for (Eigen::Index f = 0; f < faces.cols(); ++f) {
    Eigen::Matrix3d Vr, inv;
    if (frame(reference.col(faces(0, f)), reference.col(faces(1, f)), reference.col(faces(2, f)), relEps, Vr) &&
        invertFrame(Vr, inv)) {
      r.inverse[static_cast<std::size_t>(f)] = inv;
      r.status[static_cast<std::size_t>(f)] = FaceStatus::Ok;
    }
  }
  return r;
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
  // theta of eq. 2.3 from both halves of the rotation (issue 18, defect 11): cos(theta) =
  // (tr R - 1) / 2 alone (acos) loses half the digits near 0, so a motionless pose gave
  // angles of ~1e-8 (sqrt of the rounding) instead of ~1e-16, and the per-pose partitioning
  // split that noise into 10 segments. With 2 sin(theta) = |(R32 - R23, R13 - R31, R21 - R12)|
  // and 2 cos(theta) = tr R - 1, atan2 keeps full relative precision over [0, pi].
  const double s = Eigen::Vector3d(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1)).norm();
  const double c = R.trace() - 1.0;
  if (!std::isfinite(s) || !std::isfinite(c)) return 0.0;
  return std::atan2(s, c);
}

Eigen::VectorXd faceRotationAngles(const Eigen::Matrix3Xi& faces, const ReferenceFrames& reference,
                                   const Eigen::Matrix3Xd& pose, std::vector<bool>* valid) {
  Eigen::VectorXd theta(faces.cols());
  if (valid) valid->assign(static_cast<std::size_t>(faces.cols()), false);
  for (Eigen::Index f = 0; f < faces.cols(); ++f) {
    theta[f] = std::numeric_limits<double>::quiet_NaN();
    if (reference.status[static_cast<std::size_t>(f)] != FaceStatus::Ok) continue;
    const DeformationGradient g =
        gradientFromInverse(reference.inverse[static_cast<std::size_t>(f)], pose.col(faces(0, f)),
                            pose.col(faces(1, f)), pose.col(faces(2, f)), kDegenerateRelEps);
    if (g.status != FaceStatus::Ok) continue;
    theta[f] = rotationAngle(polarRotation(g.X));
    if (valid) (*valid)[static_cast<std::size_t>(f)] = true;
  }
  return theta;
}

Eigen::VectorXd faceRotationAngles(const Eigen::Matrix3Xi& faces, const Eigen::Matrix3Xd& reference,
                                   const Eigen::Matrix3Xd& pose, std::vector<bool>* valid) {
  return faceRotationAngles(faces, referenceFrames(faces, reference), pose, valid);
}

Eigen::VectorXd vertexRotationAngles(const Eigen::Matrix3Xi& faces, const Eigen::Matrix3Xd& reference,
                                     const Eigen::Matrix3Xd& pose) {
  return vertexRotationAngles(faces, referenceFrames(faces, reference), pose);
}

Eigen::VectorXd vertexRotationAngles(const Eigen::Matrix3Xi& faces, const ReferenceFrames& reference,
                                     const Eigen::Matrix3Xd& pose) {
  std::vector<bool> valid;
  const Eigen::VectorXd tf = faceRotationAngles(faces, reference, pose, &valid);
  const Eigen::Index V = pose.cols();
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
    if (count[v] > 0)
      tv[v] = sum[v] / count[v];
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
