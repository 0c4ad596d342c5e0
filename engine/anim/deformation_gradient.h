// Deformation gradients of triangles (thesis 2.2.1, eq. 2.1-2.2) and the rotation-angle
// feature extracted from them by polar decomposition.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace strata::anim {

struct MeshAnimation;

/// Why a face has no usable deformation gradient.
enum class FaceStatus {
  Ok,
  DegenerateReference,  // the reference triangle has (near) zero area: eq. 2.2's inverse does not exist
  DegeneratePose,       // the deformed triangle has (near) zero area: its fourth vertex has no direction
};

struct DeformationGradient {
  Eigen::Matrix3d X = Eigen::Matrix3d::Identity();  // X_f of eq. 2.2 (identity unless Ok)
  FaceStatus status = FaceStatus::Ok;
};

/// A triangle is treated as degenerate when its coordinates are not finite or when
/// |e1 x e2| <= relEps * max(|e1|, |e2|, |e3|)^2, i.e. when its smallest angle is below about
/// relEps radians (scale invariant): past that, the inverse in eq. 2.2 amplifies the input's
/// rounding by more than 1 / relEps.
inline constexpr double kDegenerateRelEps = 1e-8;

/// The fourth vertex along the normal (Sumner & Popovic): v4 = v1 + n / sqrt(|n|),
/// n = (v2 - v1) x (v3 - v1). Returns false for a degenerate triangle.
bool fourthVertex(const Eigen::Vector3d& v1, const Eigen::Vector3d& v2, const Eigen::Vector3d& v3, Eigen::Vector3d& v4,
                  double relEps = kDegenerateRelEps);

/// X_f = [v2'-v1' v3'-v1' v4'-v1'] [v2-v1 v3-v1 v4-v1]^-1 (eq. 2.1-2.2), reference triangle
/// (r1, r2, r3), deformed (d1, d2, d3).
DeformationGradient deformationGradient(const Eigen::Vector3d& r1, const Eigen::Vector3d& r2, const Eigen::Vector3d& r3,
                                        const Eigen::Vector3d& d1, const Eigen::Vector3d& d2, const Eigen::Vector3d& d3,
                                        double relEps = kDegenerateRelEps);

/// Rotational part R_f of X_f = U S V^T = (U V^T)(V S V^T) (polar decomposition by SVD).
/// A reflection (det(U V^T) < 0, from a flipped triangle) is fixed by negating the
/// singular vector of the smallest singular value, so that R_f is a proper rotation.
Eigen::Matrix3d polarRotation(const Eigen::Matrix3d& X);

/// theta = arccos((trace(R) - 1) / 2) in [0, pi], argument clamped to [-1, 1] so that
/// rounding never produces NaN.
double rotationAngle(const Eigen::Matrix3d& R);

/// The reference half of eq. 2.2 for every face, [v2-v1 v3-v1 v4-v1]^-1, computed once per
/// reference pose and reused for every pose measured against it.
struct ReferenceFrames {
  std::vector<Eigen::Matrix3d> inverse;  // identity where status != Ok
  std::vector<FaceStatus> status;        // Ok or DegenerateReference
};
ReferenceFrames referenceFrames(const Eigen::Matrix3Xi& faces, const Eigen::Matrix3Xd& reference,
                                double relEps = kDegenerateRelEps);

/// Per-face rotation angles of `pose` against the reference frames; faces whose gradient
/// is not Ok get NaN here and `valid[f] = false`.
Eigen::VectorXd faceRotationAngles(const Eigen::Matrix3Xi& faces, const ReferenceFrames& reference,
                                   const Eigen::Matrix3Xd& pose, std::vector<bool>* valid = nullptr);

/// theta_v from precomputed reference frames (see below).
Eigen::VectorXd vertexRotationAngles(const Eigen::Matrix3Xi& faces, const ReferenceFrames& reference,
                                     const Eigen::Matrix3Xd& pose);

/// Per-face rotation angles of `pose` against `reference` (both 3 x V); faces whose
/// gradient is not Ok get NaN here and `valid[f] = false`.
Eigen::VectorXd faceRotationAngles(const Eigen::Matrix3Xi& faces, const Eigen::Matrix3Xd& reference,
                                   const Eigen::Matrix3Xd& pose, std::vector<bool>* valid = nullptr);

/// theta_v: the mean of theta_f over the valid faces around each vertex. A vertex with no
/// valid face takes the mean of its neighbours' values (one sweep, then 0), never NaN.
Eigen::VectorXd vertexRotationAngles(const Eigen::Matrix3Xi& faces, const Eigen::Matrix3Xd& reference,
                                     const Eigen::Matrix3Xd& pose);

}  // namespace strata::anim
