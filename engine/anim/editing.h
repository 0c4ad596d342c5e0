// Animation editing of thesis 4.1.3: edit any pose of a pose-to-pose fit, refit only its
// incoming transform Q~^e (pose e-1 -> edited pose e) and let the unchanged later
// transforms carry the edit on (eq. 4.18-4.19); or edit the rest pose (Fig. 4.2).
#pragma once

#include <Eigen/Core>

#include "anim/fitting.h"

namespace strata::anim {

/// Replaces pose `e`'s incoming transform by the fit from the reproduced pose e-1 (the rest
/// pose for e = 0) to `editedPose` (affine for LBS, rigid for DQS), keeping every other
/// transform. For a PoseToPose fit the later poses follow by eq. 4.18 up to the next anchor
/// (SkinFit::anchors; a fit with driftBound 0 has none, so the edit reaches every later
/// pose; an anchored pose e is refitted from the rest pose); for a RestPose fit
/// only pose e changes (its M^e), which is the baseline's limitation the thesis points
/// out. Throws InputError when e is out of range or editedPose has the wrong size.
void editPose(SkinFit& fit, int e, const Eigen::Matrix3Xd& editedPose);

/// Rest-pose editing: the same transforms applied to a new reference shape.
void editRestPose(SkinFit& fit, const Eigen::Matrix3Xd& newRest);

/// Eq. 4.19 for one vertex of an LBS fit: T_j^(t0,t1) = prod_{t=t0..t1} (sum_b w_bj Q_b^t),
/// later poses on the left (identity when t1 < t0). Poses are 0-based. An anchor
/// (SkinFit::anchors) at t0 < t <= t1 restarts the product there: the result then maps the
/// rest pose, not pose t0-1, to pose t1.
Affine34 composedRange(const SkinFit& fit, int vertex, int t0, int t1);

}  // namespace strata::anim
