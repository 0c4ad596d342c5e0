// Skinning approximation error (thesis 2.3.4): E_RMS of eq. 2.7 (Kavan et al. [69]) and
// the distortion percentage. Both compare the k original poses A with the k approximated
// poses A' (3k x n each).
#pragma once

#include <vector>

#include <Eigen/Core>

namespace strata::anim {

struct BoundingSphere {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0;
};

/// Bounding sphere of the points: centre of the axis-aligned box, radius the largest
/// distance to it (not the minimal sphere; within a factor sqrt(3) of it, and the same
/// choice for every method compared, which is what the table needs).
BoundingSphere boundingSphere(const Eigen::Matrix3Xd& points);

struct SkinError {
  double erms = 0;        // 1000 * ||A - A'||_F / sqrt(3 n k), model scaled to a unit sphere
  double distortion = 0;  // 100 * ||A - A'||_F / ||A - E(A)||_F  (E(A): per pose mean vertex)
  double maxVertex = 0;   // largest vertex distance, in unit-sphere units
};

/// The scale is 1 / radius of the bounding sphere of the original rest pose (eq. 2.7
/// requires the model in a unit bounding sphere; E_RMS is translation invariant, so only
/// the scale matters). Throws InputError on a pose count or vertex count mismatch.
SkinError skinError(const Eigen::Matrix3Xd& originalRest, const std::vector<Eigen::Matrix3Xd>& original,
                    const std::vector<Eigen::Matrix3Xd>& approximated);

}  // namespace strata::anim
