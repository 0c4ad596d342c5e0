#include "anim/corrections.h"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "anim/skin_error.h"
#include "core/error.h"

namespace strata::anim {

Eigen::VectorXd solveConvexWeights(const Eigen::MatrixXd& gIn, const Eigen::VectorXd& h) {
  const int m = static_cast<int>(h.size());
  if (m <= 0 || m > 8 || gIn.rows() != m || gIn.cols() != m)
    throw InputError("convex weights", "supports 1 to 8 unknowns, got " + std::to_string(m));
  Eigen::MatrixXd g = gIn;
  const double ridge = 1e-10 * std::max(g.diagonal().cwiseAbs().maxCoeff(), 1e-300);
  g.diagonal().array() += ridge;
  Eigen::VectorXd best = Eigen::VectorXd::Zero(m);
  double bestObj = std::numeric_limits<double>::infinity();
  std::vector<int> idx;
  for (unsigned mask = 1; mask < (1u << m); ++mask) {
    idx.clear();
    for (int i = 0; i < m; ++i)
      if (mask & (1u << i)) idx.push_back(i);
    const int s = static_cast<int>(idx.size());
    Eigen::VectorXd x = Eigen::VectorXd::Zero(m);
    if (s == 1) {
      x[idx[0]] = 1.0;
    } else {
      // Eq. 4.15: x_last = 1 - sum_{i<last} x_i. With y the first s-1 unknowns,
      // x_S = e_last + D y, D = [I; -1^T]; minimise (e + D y)^T G_S (e + D y) - 2 h_S^T (e + D y).
      Eigen::MatrixXd gs(s, s);
      Eigen::VectorXd hs(s);
      for (int a = 0; a < s; ++a) {
        hs[a] = h[idx[static_cast<std::size_t>(a)]];
        for (int b = 0; b < s; ++b) gs(a, b) = g(idx[static_cast<std::size_t>(a)], idx[static_cast<std::size_t>(b)]);
      }
      Eigen::MatrixXd d = Eigen::MatrixXd::Zero(s, s - 1);
      d.topRows(s - 1).setIdentity();
      d.row(s - 1).setConstant(-1.0);
      Eigen::VectorXd e = Eigen::VectorXd::Zero(s);
      e[s - 1] = 1.0;
      const Eigen::MatrixXd lhs = d.transpose() * gs * d;
      const Eigen::VectorXd rhs = d.transpose() * (hs - gs * e);
      const Eigen::VectorXd y = lhs.ldlt().solve(rhs);
      if (!y.allFinite()) continue;
      const Eigen::VectorXd xs = e + d * y;
      if (xs.minCoeff() < -1e-12) continue;  // infeasible face: another support wins
      for (int a = 0; a < s; ++a) x[idx[static_cast<std::size_t>(a)]] = std::max(0.0, xs[a]);
      x /= x.sum();
    }
    const double obj = x.dot(gIn * x) - 2.0 * h.dot(x);
    if (obj < bestObj) {
      bestObj = obj;
      best = x;
    }
  }
  return best;
}

namespace {
double ermsOf(const SkinFit& fit, const std::vector<Eigen::Matrix3Xd>& targets, const Eigen::Matrix3Xd& scaleRest) {
  return skinError(scaleRest, targets, reproduce(fit)).erms;
}
}  // namespace

CorrectionReport correctRestVertices(SkinFit& fit, const std::vector<Eigen::Matrix3Xd>& targets) {
  if (static_cast<int>(targets.size()) != fit.poseCount())
    throw InputError("vertex corrections", "pose count differs from the fit");
  const Eigen::Matrix3Xd originalRest = fit.rest;
  CorrectionReport rep;
  const auto n = static_cast<std::size_t>(fit.rest.cols());
  std::vector<Eigen::Matrix3d> ata(n, Eigen::Matrix3d::Zero());
  std::vector<Eigen::Vector3d> atb(n, Eigen::Vector3d::Zero());
  double err2 = 0;
  forEachVertexTransform(fit, [&](int t, const std::vector<Affine34>& tj) {
    const Eigen::Matrix3Xd& target = targets[static_cast<std::size_t>(t)];
    for (std::size_t j = 0; j < n; ++j) {
      const auto c = static_cast<Eigen::Index>(j);
      const Eigen::Matrix3d nb = tj[j].leftCols<3>();  // the "over-bar" 3x3 part of T_j^t
      const Eigen::Vector3d e = target.col(c) - (nb * fit.rest.col(c) + tj[j].col(3));  // e_j^t
      err2 += e.squaredNorm();
      ata[j].noalias() += nb.transpose() * nb;
      atb[j].noalias() += nb.transpose() * e;
    }
  });
  for (std::size_t j = 0; j < n; ++j) {
    Eigen::Matrix3d a = ata[j];
    a.diagonal().array() += 1e-10 * std::max(a.trace() / 3.0, 1e-300);
    const Eigen::Vector3d ev = a.ldlt().solve(atb[j]);
    if (ev.allFinite()) fit.rest.col(static_cast<Eigen::Index>(j)) += ev;
  }
  const BoundingSphere s = boundingSphere(originalRest);
  const double scale = s.radius > 0 ? 1.0 / s.radius : 1.0;
  const double k = static_cast<double>(targets.size());
  rep.ermsBefore = 1000.0 * std::sqrt(err2) * scale / std::sqrt(3.0 * static_cast<double>(n) * k);
  rep.ermsAfter = ermsOf(fit, targets, originalRest);
  return rep;
}

CorrectionReport correctWeights(SkinFit& fit, const std::vector<Eigen::Matrix3Xd>& targets) {
  if (static_cast<int>(targets.size()) != fit.poseCount())
    throw InputError("weight corrections", "pose count differs from the fit");
  CorrectionReport rep;
  rep.ermsBefore = ermsOf(fit, targets, fit.rest);
  const SkinWeights oldWeights = fit.weights;
  const std::vector<BonePose> oldTransforms = fit.transforms;
  const int n = static_cast<int>(fit.rest.cols());
  // Per vertex Gram matrix of the columns a_b = stack_t (X_b^t v_j^(t-1)) (eq. 4.14's A).
  std::vector<Eigen::Matrix4d> g(static_cast<std::size_t>(n), Eigen::Matrix4d::Zero());
  std::vector<Eigen::Vector4d> h(static_cast<std::size_t>(n), Eigen::Vector4d::Zero());
  for (int t = 0; t < fit.poseCount(); ++t) {
    const BonePose& bones = fit.transforms[static_cast<std::size_t>(t)];
    const Eigen::Matrix3Xd& src = fit.fromRest(t) ? fit.rest : targets[static_cast<std::size_t>(t - 1)];
    const Eigen::Matrix3Xd& dst = targets[static_cast<std::size_t>(t)];
    for (int j = 0; j < n; ++j) {
      Eigen::Matrix<double, 3, 4> a;
      for (int s = 0; s < kMaxInfluences; ++s) {
        const Affine34& m = bones[static_cast<std::size_t>(fit.weights.bone(s, j))];
        a.col(s) = m.leftCols<3>() * src.col(j) + m.col(3);
      }
      g[static_cast<std::size_t>(j)].noalias() += a.transpose() * a;
      h[static_cast<std::size_t>(j)].noalias() += a.transpose() * dst.col(j);
    }
  }
  for (int j = 0; j < n; ++j) {
    // Only slots that carry a weight or name a distinct bone are unknowns (unused slots
    // point at bone 0 and would duplicate it).
    std::vector<int> slots;
    for (int s = 0; s < kMaxInfluences; ++s) {
      bool dup = false;
      for (int o : slots) dup |= fit.weights.bone(o, j) == fit.weights.bone(s, j);
      if (!dup && (fit.weights.weight(s, j) > 0 || s > 0)) slots.push_back(s);
    }
    const int m = static_cast<int>(slots.size());
    Eigen::MatrixXd gs(m, m);
    Eigen::VectorXd hs(m);
    for (int a = 0; a < m; ++a) {
      hs[a] = h[static_cast<std::size_t>(j)][slots[static_cast<std::size_t>(a)]];
      for (int b = 0; b < m; ++b)
        gs(a, b) =
            g[static_cast<std::size_t>(j)](slots[static_cast<std::size_t>(a)], slots[static_cast<std::size_t>(b)]);
    }
    const Eigen::VectorXd x = solveConvexWeights(gs, hs);
    Eigen::Vector4d nw = Eigen::Vector4d::Zero();
    for (int a = 0; a < m; ++a) nw[slots[static_cast<std::size_t>(a)]] = x[a];
    fit.weights.weight.col(j) = nw;
  }
  // Step back along the segment old -> new weights (a convex combination of convex
  // weights stays convex) while the refitted error does not fall: the p2p surrogate of
  // eq. 4.13 can overshoot. Keep the best of the tried steps, or the old fit.
  const SkinWeights newWeights = fit.weights;
  double best = rep.ermsBefore;
  SkinWeights bestWeights = oldWeights;
  std::vector<BonePose> bestTransforms = oldTransforms;
  std::vector<char> bestAnchors = fit.anchors;
  std::vector<double> bestBlend = fit.driftBlend;
  for (double alpha : {1.0, 0.5, 0.25}) {
    fit.weights.weight = oldWeights.weight + alpha * (newWeights.weight - oldWeights.weight);
    refitTransforms(fit, targets);
    const double e = ermsOf(fit, targets, fit.rest);
    if (e < best) {
      best = e;
      bestWeights = fit.weights;
      bestTransforms = fit.transforms;
      bestAnchors = fit.anchors;
      bestBlend = fit.driftBlend;
      rep.step = alpha;
      break;  // the largest step that helps
    }
  }
  fit.weights = bestWeights;
  fit.transforms = bestTransforms;
  fit.anchors = bestAnchors;
  fit.driftBlend = bestBlend;
  rep.accepted = best < rep.ermsBefore;
  rep.ermsAfter = best;
  return rep;
}

}  // namespace strata::anim
