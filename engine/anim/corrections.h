// Skin corrections of thesis 4.1.2: rest-pose vertex displacements (eq. 4.12, and eq. 4.16
// for DQS) and weight corrections with non-negativity and convexity (eq. 4.13-4.15, eq.
// 4.17 for DQS). Both change only the rest pose / the weights: no extra storage.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "anim/fitting.h"

namespace strata::anim {

/// min_x x^T G x - 2 h^T x subject to x >= 0, sum x = 1 (m <= 8 unknowns): the convex
/// least squares of eq. 4.13-4.15 given its Gram matrix G = A^T A and h = A^T b.
///
/// Method: exact active-set by enumeration. For every non-empty support S (2^m - 1 <= 255
/// subsets; 15 for the 4 influences of a vertex) the equality-constrained problem on S is
/// solved in closed form, with the sum-to-one constraint eliminated by substitution as in
/// eq. 4.15 (x_last = 1 - sum of the others); the feasible (x >= 0) solution of lowest
/// objective is the global optimum, because the QP is convex and its minimiser lies in the
/// relative interior of one face of the simplex. Chosen over an iterative NNLS because it
/// has no tolerance or iteration cap and costs a few 4x4 solves per vertex; over a penalty
/// for the sum because the constraint then holds exactly (weights stay convex for DQS).
/// G is regularised by a relative 1e-10 ridge so degenerate columns (two bones moving the
/// vertex identically) give a finite, unique answer.
Eigen::VectorXd solveConvexWeights(const Eigen::MatrixXd& g, const Eigen::VectorXd& h);

struct CorrectionReport {
  double ermsBefore = 0;
  double ermsAfter = 0;
  bool accepted = true;  // false: the step raised the error and was undone
  double step = 1.0;     // weight corrections: the fraction of the correction kept
};

/// Eq. 4.12 (LBS) / eq. 4.16 (DQS): per vertex, the displacement e_j of the rest pose that
/// minimises sum_t |T_j^t (v_j + e_j) - v_j^t|^2 with T_j^t the per-vertex transforms of
/// forEachVertexTransform (for DQS they do not depend on the rest position, so 4.16 is the
/// same 3x3 linear least squares). Solved per vertex from its 3x3 normal equations with a
/// relative 1e-10 ridge. Never raises the error (e = 0 is feasible).
CorrectionReport correctRestVertices(SkinFit& fit, const std::vector<Eigen::Matrix3Xd>& targets);

/// Eq. 4.13-4.15: per vertex, new convex weights over its current influences minimising
/// sum_t |sum_b w_b Q_b^t v_j^(t-1) - v_j^t|^2, where (the thesis' assumption) v^(t-1) is
/// the *original* pose t-1 for p2p fitting and the rest pose for rest-pose fitting. For DQS
/// (eq. 4.17) the dual quaternion blend is linearised: each bone's rigid map of the vertex
/// is blended linearly; this is exact when the influencing bones agree and a first-order
/// approximation otherwise. The transforms are then refitted for the new weights (the p2p
/// chain depends on them). If the error rose (the p2p surrogate is not the reproduction
/// error) half and a quarter of the correction are tried; if none helps it is undone. Run before correctRestVertices,
/// as 4.1.2 prescribes.
CorrectionReport correctWeights(SkinFit& fit, const std::vector<Eigen::Matrix3Xd>& targets);

}  // namespace strata::anim
