#include "anim/fitting.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "anim/parallel.h"
#include "core/error.h"

namespace strata::anim {

const char* toString(SkinModel m) { return m == SkinModel::Lbs ? "lbs" : "dqs"; }
const char* toString(TransformKind k) { return k == TransformKind::Affine ? "affine" : "rigid"; }
const char* toString(FitMethod m) { return m == FitMethod::RestPose ? "rest" : "p2p"; }

Affine34 identityAffine() {
  Affine34 m = Affine34::Zero();
  m.leftCols<3>().setIdentity();
  return m;
}

Affine34 compose(const Affine34& a, const Affine34& b) {
  Affine34 r;
  r.leftCols<3>() = a.leftCols<3>() * b.leftCols<3>();
  r.col(3) = a.leftCols<3>() * b.col(3) + a.col(3);
  return r;
}

namespace {

const Affine34& priorOf(const BonePose& prior, std::size_t b, const Affine34& fallback) {
  return b < prior.size() ? prior[b] : fallback;
}

// Normal equations of the all-bones affine fit. The design row of vertex j is
// a_j = [w_1j (s_j, 1), ..., w_Bj (s_j, 1)] (4B entries, at most 16 non-zero: 4 influences);
// the three target coordinates share G = sum_j a_j a_j^T, so one factorisation serves
// all three right-hand sides, and in rest-pose fitting (source = rest for every pose)
// all poses.
class AffineSolver {
 public:
  AffineSolver(const Eigen::Matrix3Xd& source, const SkinWeights& w, double regularization)
      : source_(source), w_(w), bones_(w.boneCount) {
    const int n4 = 4 * bones_;
    Eigen::MatrixXd g = Eigen::MatrixXd::Zero(n4, n4);
    for (int j = 0; j < w.vertexCount(); ++j) {
      const Eigen::Vector4d s(source(0, j), source(1, j), source(2, j), 1.0);
      for (int a = 0; a < kMaxInfluences; ++a) {
        const double wa = w.weight(a, j);
        if (wa == 0.0) continue;
        for (int b = 0; b < kMaxInfluences; ++b) {
          const double wb = w.weight(b, j);
          if (wb == 0.0) continue;
          g.block<4, 4>(4 * w.bone(a, j), 4 * w.bone(b, j)).noalias() += (wa * wb) * (s * s.transpose());
        }
      }
    }
    // Tikhonov toward the prior: lambda_b = r * (mean diagonal of bone b's block) plus a
    // floor r * 1e-3 * (mean over all bones) so that a bone without any vertex is still
    // determined (it then equals the prior exactly).
    double meanDiag = g.diagonal().mean();
    if (!(meanDiag > 0)) meanDiag = 1.0;
    lambda_.resize(bones_);
    for (int b = 0; b < bones_; ++b) {
      lambda_[b] = regularization * (g.block<4, 4>(4 * b, 4 * b).trace() / 4.0 + 1e-3 * meanDiag);
      g.block<4, 4>(4 * b, 4 * b).diagonal().array() += lambda_[b];
    }
    ldlt_.compute(g);
  }

  BonePose solve(const Eigen::Matrix3Xd& target, const BonePose& prior) const {
    const Affine34 id = identityAffine();
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(4 * bones_, 3);
    for (int j = 0; j < w_.vertexCount(); ++j) {
      const Eigen::Vector4d s(source_(0, j), source_(1, j), source_(2, j), 1.0);
      const Eigen::RowVector3d d = target.col(j).transpose();
      for (int a = 0; a < kMaxInfluences; ++a) {
        const double wa = w_.weight(a, j);
        if (wa != 0.0) rhs.block<4, 3>(4 * w_.bone(a, j), 0).noalias() += (wa * s) * d;
      }
    }
    for (int b = 0; b < bones_; ++b)
      rhs.block<4, 3>(4 * b, 0) +=
          lambda_[static_cast<std::size_t>(b)] * priorOf(prior, static_cast<std::size_t>(b), id).transpose();
    const Eigen::MatrixXd x = ldlt_.solve(rhs);
    BonePose out(static_cast<std::size_t>(bones_));
    for (int b = 0; b < bones_; ++b) out[static_cast<std::size_t>(b)] = x.block<4, 3>(4 * b, 0).transpose();
    return out;
  }

 private:
  const Eigen::Matrix3Xd& source_;
  const SkinWeights& w_;
  int bones_;
  std::vector<double> lambda_;
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
};

DualQuatPose dualQuatsOf(const BonePose& bones) {
  DualQuatPose q;
  q.reserve(bones.size());
  for (const auto& m : bones) q.push_back(DualQuat::fromMatrix(m));  // already rigid (fitRigidBones)
  return q;
}

void checkInputs(const Eigen::Matrix3Xd& rest, const std::vector<Eigen::Matrix3Xd>& targets, const SkinWeights& w) {
  if (targets.empty()) throw InputError("skin fit", "no poses to fit");
  validateWeights(w, static_cast<int>(rest.cols()), "skin fit weights");
  if (!rest.allFinite()) throw InputError("skin fit", "rest pose has a non-finite coordinate");
  for (std::size_t t = 0; t < targets.size(); ++t)
    if (targets[t].cols() != rest.cols() || !targets[t].allFinite())
      throw InputError("skin fit", "pose " + std::to_string(t) + " has a wrong vertex count or a non-finite value");
}

}  // namespace

BonePose fitAffineBones(const Eigen::Matrix3Xd& source, const Eigen::Matrix3Xd& target, const SkinWeights& w,
                        double regularization, const BonePose& prior) {
  return AffineSolver(source, w, regularization).solve(target, prior);
}

BonePose fitRigidBones(const Eigen::Matrix3Xd& source, const Eigen::Matrix3Xd& target, const SkinWeights& w,
                       double regularization, const BonePose& prior) {
  const int nb = w.boneCount;
  std::vector<double> sw(static_cast<std::size_t>(nb), 0.0);
  std::vector<Eigen::Vector3d> ss(static_cast<std::size_t>(nb), Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> st(static_cast<std::size_t>(nb), Eigen::Vector3d::Zero());
  std::vector<Eigen::Matrix3d> sst(static_cast<std::size_t>(nb), Eigen::Matrix3d::Zero());
  std::vector<double> sss(static_cast<std::size_t>(nb), 0.0);
  for (int j = 0; j < w.vertexCount(); ++j)
    for (int a = 0; a < kMaxInfluences; ++a) {
      const double wa = w.weight(a, j);
      if (wa == 0.0) continue;
      const auto b = static_cast<std::size_t>(w.bone(a, j));
      sw[b] += wa;
      ss[b] += wa * source.col(j);
      st[b] += wa * target.col(j);
      sst[b].noalias() += wa * source.col(j) * target.col(j).transpose();
      sss[b] += wa * source.col(j).squaredNorm();
    }
  const Affine34 id = identityAffine();
  BonePose out(static_cast<std::size_t>(nb));
  for (std::size_t b = 0; b < out.size(); ++b) {
    const Affine34& p = priorOf(prior, b, id);
    if (!(sw[b] > 0)) {  // a bone that drives no vertex keeps its prior
      out[b] = p;
      continue;
    }
    const Eigen::Vector3d cs = ss[b] / sw[b], ct = st[b] / sw[b];
    // Weighted cross-covariance H = sum w (s - cs)(t - ct)^T; max tr(R H) is Kabsch. The
    // prior adds lambda tr(R R0^T), i.e. H += lambda R0^T: when H is rank deficient
    // (collinear or single-vertex bones) the free rotation is taken from the prior.
    Eigen::Matrix3d h = sst[b] - sw[b] * cs * ct.transpose();
    const double spread = std::max(sss[b] - sw[b] * cs.squaredNorm(), 0.0);
    const double lambda = regularization * spread + 1e-12 * (spread + 1e-300);
    h += lambda * p.leftCols<3>().transpose();
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d v = svd.matrixV();
    if ((v * svd.matrixU().transpose()).determinant() < 0) v.col(2) *= -1.0;  // reflection -> rotation
    Eigen::Matrix3d r = v * svd.matrixU().transpose();
    if (!r.allFinite()) r = p.leftCols<3>();
    out[b].leftCols<3>() = r;
    out[b].col(3) = ct - r * cs;
  }
  return out;
}

double refineDqsBones(const Eigen::Matrix3Xd& source, const Eigen::Matrix3Xd& target, const SkinWeights& w,
                      BonePose& bones, int iterations, double regularization) {
  const int n = static_cast<int>(source.cols());
  const int nb = w.boneCount;
  auto squaredError = [&](const BonePose& b) { return (skinDqs(source, w, dualQuatsOf(b)) - target).squaredNorm(); };
  double err = squaredError(bones);
  if (iterations <= 0 || n == 0) return err;
  // Pivot of each bone's rotation parameters: its weighted centroid (decouples rotation
  // from translation); finite-difference steps relative to the model size.
  std::vector<Eigen::Vector3d> centre(static_cast<std::size_t>(nb), Eigen::Vector3d::Zero());
  std::vector<double> mass(static_cast<std::size_t>(nb), 0.0);
  for (int j = 0; j < n; ++j)
    for (int a = 0; a < kMaxInfluences; ++a) {
      const auto b = static_cast<std::size_t>(w.bone(a, j));
      centre[b] += w.weight(a, j) * source.col(j);
      mass[b] += w.weight(a, j);
    }
  for (std::size_t b = 0; b < centre.size(); ++b)
    if (mass[b] > 0) centre[b] /= mass[b];
  const Eigen::Vector3d mean = source.rowwise().mean();  // evaluated once (lazily it is O(n^2))
  const double scale = std::max((source.colwise() - mean).colwise().norm().maxCoeff(), 1e-12);
  const double hRot = 1e-6, hTr = 1e-6 * scale;
  // A perturbation p (6) of bone b: x -> R(p_rot) (x - c) + c + p_tr applied after the bone.
  auto perturb = [&](const Affine34& m, const Eigen::Matrix<double, 6, 1>& p, const Eigen::Vector3d& c) {
    const double angle = p.head<3>().norm();
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    if (angle > 0) r = Eigen::AngleAxisd(angle, p.head<3>() / angle).toRotationMatrix();
    Affine34 d;
    d.leftCols<3>() = r;
    d.col(3) = c - r * c + p.tail<3>();
    return compose(d, m);
  };
  double mu = 1e-3;
  const int dim = 6 * nb;
  for (int it = 0; it < iterations; ++it) {
    const DualQuatPose dq = dualQuatsOf(bones);
    // The 6 perturbed dual quaternions of every bone.
    std::vector<DualQuat> pert(static_cast<std::size_t>(dim));
    for (int b = 0; b < nb; ++b)
      for (int p = 0; p < 6; ++p) {
        Eigen::Matrix<double, 6, 1> v = Eigen::Matrix<double, 6, 1>::Zero();
        v[p] = p < 3 ? hRot : hTr;
        // The bone's centroid after the bone's motion: where its rotation pivots now.
        const Affine34& m = bones[static_cast<std::size_t>(b)];
        const Eigen::Vector3d c = m.leftCols<3>() * centre[static_cast<std::size_t>(b)] + m.col(3);
        pert[static_cast<std::size_t>(6 * b + p)] = DualQuat::fromMatrix(nearestRigid(perturb(m, v, c)));
      }
    Eigen::MatrixXd jtj = Eigen::MatrixXd::Zero(dim, dim);
    Eigen::VectorXd jtr = Eigen::VectorXd::Zero(dim);
    DualQuatPose local = dq;
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector3d base = blendDualQuat(w, j, dq).transformPoint(source.col(j));
      const Eigen::Vector3d r = base - target.col(j);
      Eigen::Matrix<double, 3, 24> jac;
      int idx[24];
      int cols = 0;
      for (int a = 0; a < kMaxInfluences; ++a) {
        if (w.weight(a, j) == 0.0) continue;
        const int b = w.bone(a, j);
        bool seen = false;
        for (int c = 0; c < cols; c += 6) seen |= idx[c] == 6 * b;
        if (seen) continue;
        for (int p = 0; p < 6; ++p) {
          local[static_cast<std::size_t>(b)] = pert[static_cast<std::size_t>(6 * b + p)];
          const Eigen::Vector3d moved = blendDualQuat(w, j, local).transformPoint(source.col(j));
          jac.col(cols) = (moved - base) / (p < 3 ? hRot : hTr);
          idx[cols++] = 6 * b + p;
        }
        local[static_cast<std::size_t>(b)] = dq[static_cast<std::size_t>(b)];
      }
      for (int x = cols; x < 24; ++x) jac.col(x).setZero();
      const Eigen::Matrix<double, 24, 24> local2 = jac.transpose() * jac;  // fixed size: no allocation
      const Eigen::Matrix<double, 24, 1> localR = jac.transpose() * r;
      for (int x = 0; x < cols; ++x) {
        jtr[idx[x]] += localR[x];
        for (int y = 0; y < cols; ++y) jtj(idx[x], idx[y]) += local2(x, y);
      }
    }
    const double meanDiag = std::max(jtj.diagonal().mean(), 1e-300);
    bool improved = false;
    for (int attempt = 0; attempt < 4 && !improved; ++attempt) {
      Eigen::MatrixXd a = jtj;
      a.diagonal() += mu * jtj.diagonal() + Eigen::VectorXd::Constant(dim, (regularization + 1e-12) * meanDiag);
      const Eigen::VectorXd step = a.ldlt().solve(-jtr);
      if (!step.allFinite()) break;
      BonePose trial = bones;
      for (int b = 0; b < nb; ++b) {
        const Affine34& m = bones[static_cast<std::size_t>(b)];
        const Eigen::Vector3d c = m.leftCols<3>() * centre[static_cast<std::size_t>(b)] + m.col(3);
        trial[static_cast<std::size_t>(b)] = nearestRigid(perturb(m, step.segment<6>(6 * b), c));
      }
      const double e = squaredError(trial);
      if (e < err) {
        bones = std::move(trial);
        err = e;
        mu = std::max(mu / 3.0, 1e-9);
        improved = true;
      } else {
        mu *= 8.0;
      }
    }
    if (!improved) break;
  }
  return err;
}

BoneMembers boneMembers(const SkinWeights& w) {
  BoneMembers members(static_cast<std::size_t>(w.boneCount));
  for (int j = 0; j < w.vertexCount(); ++j)
    for (int a = 0; a < kMaxInfluences; ++a)
      if (w.weight(a, j) > 0) members[static_cast<std::size_t>(w.bone(a, j))].push_back({j, w.weight(a, j)});
  return members;
}

double refineRigidLbsBones(const Eigen::Matrix3Xd& source, const Eigen::Matrix3Xd& target, const SkinWeights& w,
                           BonePose& bones, int sweeps) {
  if (sweeps <= 0) return (skinLbs(source, w, bones) - target).squaredNorm();
  return refineRigidLbsBones(source, target, w, bones, sweeps, boneMembers(w));
}

double refineRigidLbsBones(const Eigen::Matrix3Xd& source, const Eigen::Matrix3Xd& target, const SkinWeights& w,
                           BonePose& bones, int sweeps, const BoneMembers& members) {
  const int n = static_cast<int>(source.cols());
  const int nb = w.boneCount;
  Eigen::Matrix3Xd y = skinLbs(source, w, bones);  // current blend Y_j = sum_b w_bj M_b s_j
  if (sweeps <= 0 || n == 0) return (y - target).squaredNorm();
  for (int sweep = 0; sweep < sweeps; ++sweep)
    for (int b = 0; b < nb; ++b) {
      const auto& mem = members[static_cast<std::size_t>(b)];
      if (mem.empty()) continue;
      Affine34& m = bones[static_cast<std::size_t>(b)];
      // Block b: min over rigid X of sum_j |w_j X s_j - d_j|^2 with d_j = v_j - (Y_j - w_j M_b s_j),
      // = sum_j w_j^2 |X s_j - d_j / w_j|^2: weighted Procrustes (omega_j = w_j^2, p_j = d_j / w_j).
      double sw = 0, sss = 0;
      Eigen::Vector3d ss = Eigen::Vector3d::Zero(), sp = Eigen::Vector3d::Zero();
      Eigen::Matrix3d sps = Eigen::Matrix3d::Zero();
      for (const auto& [j, wj] : mem) {
        const Eigen::Vector3d s = source.col(j);
        const Eigen::Vector3d d = target.col(j) - y.col(j) + wj * (m.leftCols<3>() * s + m.col(3));
        const double om = wj * wj;
        sw += om;
        ss += om * s;
        sss += om * s.squaredNorm();
        sp += wj * d;  // omega p = w d
        sps.noalias() += (wj * s) * d.transpose();
      }
      if (!(sw > 0)) continue;
      const Eigen::Vector3d cs = ss / sw, cp = sp / sw;
      Eigen::Matrix3d h = sps - sw * cs * cp.transpose();
      const double spread = std::max(sss - sw * cs.squaredNorm(), 0.0);
      h += (1e-12 * spread + 1e-300) * m.leftCols<3>().transpose();  // undetermined directions keep the old rotation
      Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
      Eigen::Matrix3d v = svd.matrixV();
      if ((v * svd.matrixU().transpose()).determinant() < 0) v.col(2) *= -1.0;
      const Eigen::Matrix3d r = v * svd.matrixU().transpose();
      if (!r.allFinite()) continue;
      Affine34 next;
      next.leftCols<3>() = r;
      next.col(3) = cp - r * cs;
      for (const auto& [j, wj] : mem) {
        const Eigen::Vector3d s = source.col(j);
        y.col(j) += wj * ((next.leftCols<3>() - m.leftCols<3>()) * s + next.col(3) - m.col(3));
      }
      m = next;
    }
  return (y - target).squaredNorm();
}

Eigen::Matrix3Xd applyBones(const SkinFit& fit, const Eigen::Matrix3Xd& source, const BonePose& bones) {
  return fit.model == SkinModel::Lbs ? skinLbs(source, fit.weights, bones)
                                     : skinDqs(source, fit.weights, dualQuatsOf(bones));
}

namespace {

// One forward sweep of the sequence-level refinement of PoseToPose LBS (FitOptions::
// refineSweeps). Per vertex the cost-to-go q_t(x) = x^T H x - 2 g^T x (+ const) of the
// poses t..k-1 given x_j^t = x, stored as 6 + 3 numbers per vertex and pose.
void refineSweep(SkinFit& fit, const std::vector<Eigen::Matrix3Xd>& targets,
                 const std::function<void(int, int)>& progress) {
  const int k = fit.poseCount();
  const int n = static_cast<int>(fit.rest.cols());
  const int nb = fit.boneCount();
  const SkinWeights& w = fit.weights;
  std::vector<Eigen::Matrix<double, 9, Eigen::Dynamic>> cost(static_cast<std::size_t>(k));
  {
    std::vector<Eigen::Matrix3d> h(static_cast<std::size_t>(n), Eigen::Matrix3d::Identity());
    std::vector<Eigen::Vector3d> g(static_cast<std::size_t>(n));
    for (int j = 0; j < n; ++j) g[static_cast<std::size_t>(j)] = targets[static_cast<std::size_t>(k - 1)].col(j);
    for (int t = k - 1; t >= 0; --t) {
      if (t < k - 1 && fit.isAnchor(t + 1)) {
        // An anchor restarts the chain from the rest pose: poses t+1.. do not depend on
        // x^t, so the cost-to-go is pose t's own term.
        for (int j = 0; j < n; ++j) {
          h[static_cast<std::size_t>(j)].setIdentity();
          g[static_cast<std::size_t>(j)] = targets[static_cast<std::size_t>(t)].col(j);
        }
      } else if (t < k - 1) {
        const BonePose& next = fit.transforms[static_cast<std::size_t>(t + 1)];
        for (int j = 0; j < n; ++j) {
          const Affine34 step = blendMatrix(w, j, next);
          const Eigen::Matrix3d nn = step.leftCols<3>();
          auto& hj = h[static_cast<std::size_t>(j)];
          auto& gj = g[static_cast<std::size_t>(j)];
          gj = targets[static_cast<std::size_t>(t)].col(j) + nn.transpose() * (gj - hj * step.col(3));
          hj = Eigen::Matrix3d::Identity() + nn.transpose() * hj * nn;
        }
      }
      auto& c = cost[static_cast<std::size_t>(t)];
      c.resize(9, n);
      for (int j = 0; j < n; ++j) {
        const auto& hj = h[static_cast<std::size_t>(j)];
        c.col(j) << hj(0, 0), hj(1, 1), hj(2, 2), hj(0, 1), hj(0, 2), hj(1, 2), g[static_cast<std::size_t>(j)];
      }
    }
  }
  Eigen::Matrix3Xd source = fit.rest;  // x^(t-1) with the already refined steps
  const int dim = 12 * nb;
  for (int t = 0; t < k; ++t) {
    if (fit.isAnchor(t)) {  // anchors keep the rest-pose fit's M^t
      source = skinLbs(fit.rest, w, fit.transforms[static_cast<std::size_t>(t)]);
      if (progress) progress(t + 1, k);
      continue;
    }
    const auto& c = cost[static_cast<std::size_t>(t)];
    Eigen::MatrixXd lhs = Eigen::MatrixXd::Zero(dim, dim);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(dim);
    for (int j = 0; j < n; ++j) {
      Eigen::Matrix3d hj;
      hj << c(0, j), c(3, j), c(4, j), c(3, j), c(1, j), c(5, j), c(4, j), c(5, j), c(2, j);
      const Eigen::Vector3d gj = c.col(j).tail<3>();
      const Eigen::Vector4d s(source(0, j), source(1, j), source(2, j), 1.0);
      const Eigen::Matrix4d ss = s * s.transpose();
      for (int a = 0; a < kMaxInfluences; ++a) {
        const double wa = w.weight(a, j);
        if (wa == 0.0) continue;
        const int ba = w.bone(a, j);
        // rhs block a: w_a vec(g s^T) (column-major vec of a 3x4 matrix).
        for (int cc = 0; cc < 4; ++cc) rhs.segment<3>(12 * ba + 3 * cc) += (wa * s[cc]) * gj;
        for (int b = 0; b < kMaxInfluences; ++b) {
          const double wb = w.weight(b, j);
          if (wb == 0.0) continue;
          const int bb = w.bone(b, j);
          // block (a, b): w_a w_b (s s^T) kron H.
          for (int c1 = 0; c1 < 4; ++c1)
            for (int c2 = 0; c2 < 4; ++c2)
              lhs.block<3, 3>(12 * ba + 3 * c1, 12 * bb + 3 * c2).noalias() += (wa * wb * ss(c1, c2)) * hj;
        }
      }
    }
    BonePose& q = fit.transforms[static_cast<std::size_t>(t)];
    double meanDiag = lhs.diagonal().mean();
    if (!(meanDiag > 0)) meanDiag = 1.0;
    for (int b = 0; b < nb; ++b) {
      const double lambda = fit.regularization * (lhs.block<12, 12>(12 * b, 12 * b).trace() / 12.0 + 1e-3 * meanDiag);
      lhs.block<12, 12>(12 * b, 12 * b).diagonal().array() += lambda;
      rhs.segment<12>(12 * b) +=
          lambda * Eigen::Map<const Eigen::Matrix<double, 12, 1>>(q[static_cast<std::size_t>(b)].data());
    }
    const Eigen::VectorXd x = lhs.ldlt().solve(rhs);
    if (x.allFinite())
      for (int b = 0; b < nb; ++b) q[static_cast<std::size_t>(b)] = Eigen::Map<const Affine34>(x.data() + 12 * b);
    source = skinLbs(source, w, q);
    if (progress) progress(t + 1, k);
  }
}

void fitInto(SkinFit& fit, const std::vector<Eigen::Matrix3Xd>& targets, const std::function<void(int, int)>& progress,
             const std::vector<BonePose>& givenDirect = {}) {
  const int k = static_cast<int>(targets.size());
  fit.transforms.assign(static_cast<std::size_t>(k), {});
  const double reg = fit.regularization;
  if (fit.method == FitMethod::RestPose && fit.model == SkinModel::Lbs && fit.rigidBones()) {
    // Rigid LBS: per pose weighted Kabsch (a start: it fits each bone to its weighted
    // vertices, not the blend), then block coordinate descent on the LBS objective itself.
    // Poses are independent (prior: identity), so they run in parallel.
    std::atomic<int> done{0};
    std::mutex progressMutex;
    parallelFor(k, fit.threads, [&](int t) {
      const Eigen::Matrix3Xd& target = targets[static_cast<std::size_t>(t)];
      BonePose bones = fitRigidBones(fit.rest, target, fit.weights, reg);
      refineRigidLbsBones(fit.rest, target, fit.weights, bones, fit.rigidSweeps);
      fit.transforms[static_cast<std::size_t>(t)] = std::move(bones);
      const int d = ++done;
      if (progress) {
        std::lock_guard<std::mutex> lock(progressMutex);
        progress(d, k);
      }
    });
    return;
  }
  if (fit.method == FitMethod::RestPose) {
    // Baseline: M^t from the rest pose, independently per pose (prior: pose t-1's fit).
    std::unique_ptr<AffineSolver> solver;
    if (fit.model == SkinModel::Lbs) solver = std::make_unique<AffineSolver>(fit.rest, fit.weights, reg);
    for (int t = 0; t < k; ++t) {
      const BonePose prior = t > 0 ? fit.transforms[static_cast<std::size_t>(t - 1)] : BonePose{};
      const Eigen::Matrix3Xd& target = targets[static_cast<std::size_t>(t)];
      BonePose bones = solver ? solver->solve(target, prior) : fitRigidBones(fit.rest, target, fit.weights, reg, prior);
      if (!solver) refineDqsBones(fit.rest, target, fit.weights, bones, fit.dqsIterations, reg);
      fit.transforms[static_cast<std::size_t>(t)] = std::move(bones);
      if (progress) progress(t + 1, k);
    }
    return;
  }
  // Eq. 4.7-4.8: Q^t maps pose t-1 to pose t. The source is the reproduced pose t-1
  // (closed loop), so reproduce() gives back exactly what was fitted. Prior: identity,
  // the natural transform between two close poses (temporal coherence).
  //
  // Drift bound (FitOptions::driftBound = beta > 0; an extension): the direct (rest-pose)
  // fit of the same model and weights gives, per pose, its reproduction y^t (eq. 4.2 /
  // 4.4), its error e_rest(t) = |y^t - v^t| and its bones M^t. Step t fits Q^t(s) from the
  // reproduced pose x^(t-1) to z(s) = (1 - s) y^t + s v^t with the smallest s in [0, 1]
  // such that |Q^t(s)(x^(t-1)) - v^t| <= beta e_rest(t). s = 1 is the greedy closed-loop
  // step (the least error at pose t: if any s is feasible, s = 1 is); smaller s keeps x^t
  // nearer the direct fit's trajectory, which delays the next anchor. When s = 1 is over
  // the bound the chain has drifted (the vertex-level residual carried from x^(t-1)
  // cannot be cancelled by a blend of per-bone steps): pose t becomes an anchor, Q^t :=
  // M^t applied to the rest pose, so x^t = y^t and the recursion of eq. 4.9-4.11 restarts.
  std::vector<Eigen::Matrix3Xd> anchor;  // y^t, fitting-time only
  std::vector<double> bound2;            // (beta e_rest(t))^2, squared Frobenius norms
  std::vector<double> floor2;            // below this a step is exact (rounding level)
  std::vector<BonePose> directBones;     // M^t of the rest-pose fit (the anchors' transforms)
  fit.anchors.clear();
  fit.driftBlend.clear();
  if (fit.driftBound > 0 && fit.closedLoop) {
    SkinFit direct = fit;
    direct.method = FitMethod::RestPose;
    direct.dqsIterations = fit.dqsIterations > 0 ? fit.dqsIterations : 1;  // as `--method rest` fits
    if (givenDirect.size() == static_cast<std::size_t>(k) &&
        givenDirect.front().size() == static_cast<std::size_t>(fit.boneCount()))
      direct.transforms = givenDirect;  // e.g. the alternating fit's (better than a one-pass refit)
    else
      fitInto(direct, targets, {});
    anchor.reserve(static_cast<std::size_t>(k));
    for (int t = 0; t < k; ++t) {
      anchor.push_back(applyBones(direct, direct.rest, direct.transforms[static_cast<std::size_t>(t)]));
      const double e = (anchor.back() - targets[static_cast<std::size_t>(t)]).norm();
      // A floor relative to the pose's size (1e-7 of its norm) so that exact data does
      // not ask for an error below rounding; a greedy step under it is taken as it is.
      const double floor = 1e-7 * targets[static_cast<std::size_t>(t)].norm();
      floor2.push_back(floor * floor);
      bound2.push_back(std::pow(std::max(fit.driftBound * e, floor), 2));
    }
    directBones = std::move(direct.transforms);
    fit.anchors.assign(static_cast<std::size_t>(k), 0);
    fit.driftBlend.assign(static_cast<std::size_t>(k), 1.0);
  }
  Eigen::Matrix3Xd source = fit.rest;
  for (int t = 0; t < k; ++t) {
    const Eigen::Matrix3Xd& target = targets[static_cast<std::size_t>(t)];
    BonePose q;
    Eigen::Matrix3Xd moved;
    if (anchor.empty()) {
      q = !fit.rigidBones() ? fitAffineBones(source, target, fit.weights, reg)
                            : fitRigidBones(source, target, fit.weights, reg);
      if (fit.model == SkinModel::Dqs) refineDqsBones(source, target, fit.weights, q, fit.dqsIterations, reg);
      if (fit.model == SkinModel::Lbs && fit.rigidBones())
        refineRigidLbsBones(source, target, fit.weights, q, fit.rigidSweeps);
      if (fit.closedLoop) moved = applyBones(fit, source, q);
    } else if (t == 0) {
      // Q^0 from the rest pose is the rest-pose fit's M^0 (the same problem).
      q = directBones[0];
      moved = anchor[0];
      fit.driftBlend[0] = 0.0;
    } else {
      const Eigen::Matrix3Xd& y = anchor[static_cast<std::size_t>(t)];
      const double b2 = bound2[static_cast<std::size_t>(t)];
      double s = 1.0;
      bool feasible = true;
      if (!fit.rigidBones()) {
        // Linear least squares: Q^t(s) = (1 - s) Q_y + s Q_v exactly (one factorisation,
        // two right-hand sides), and the pose-t error is a quadratic in s.
        const AffineSolver solver(source, fit.weights, reg);
        const BonePose qy = solver.solve(y, {}), qv = solver.solve(target, {});
        const Eigen::Matrix3Xd x0 = skinLbs(source, fit.weights, qy), x1 = skinLbs(source, fit.weights, qv);
        const Eigen::Matrix3Xd d0 = x0 - target, du = x1 - x0;
        const double a = d0.squaredNorm(), b = (d0.array() * du.array()).sum(), c = du.squaredNorm();
        if (a + 2 * b + c <= floor2[static_cast<std::size_t>(t)])
          s = 1.0;  // exact to rounding
        else if (a <= b2)
          s = 0.0;
        else if (a + 2 * b + c > b2 || !(c > 0))
          feasible = false;
        else  // smaller root of c s^2 + 2 b s + (a - b2) = 0, in (0, 1]
          s = std::clamp((-b - std::sqrt(std::max(b * b - c * (a - b2), 0.0))) / c, 0.0, 1.0);
        if (feasible) {
          q.resize(qy.size());
          for (std::size_t i = 0; i < q.size(); ++i) q[i] = (1.0 - s) * qy[i] + s * qv[i];
          moved = (1.0 - s) * x0 + s * x1;
        }
      } else {
        // Rigid: Kabsch (+ optional LM) of the blended target; nonlinear in s, so the
        // smallest feasible s is found by bisection (the error at s = 1 is the least).
        auto step = [&](double sv, BonePose& qs, Eigen::Matrix3Xd& xs) {
          const Eigen::Matrix3Xd z = (1.0 - sv) * y + sv * target;
          qs = fitRigidBones(source, z, fit.weights, reg);
          if (fit.model == SkinModel::Dqs)
            refineDqsBones(source, z, fit.weights, qs, fit.dqsIterations, reg);
          else
            refineRigidLbsBones(source, z, fit.weights, qs, fit.rigidSweeps);
          xs = applyBones(fit, source, qs);
          return (xs - target).squaredNorm();
        };
        BonePose q1;
        Eigen::Matrix3Xd x1;
        const double e1 = step(1.0, q1, x1);
        if (e1 <= floor2[static_cast<std::size_t>(t)]) {
          s = 1.0;  // exact to rounding
          q = std::move(q1);
          moved = std::move(x1);
        } else if (e1 > b2) {
          feasible = false;
        } else if (step(0.0, q, moved) <= b2) {
          s = 0.0;
        } else {
          double lo = 0.0, hi = 1.0;
          for (int it = 0; it < 6; ++it) {  // s to 1/64
            const double mid = 0.5 * (lo + hi);
            BonePose qm;
            Eigen::Matrix3Xd xm;
            if (step(mid, qm, xm) <= b2) {
              hi = mid;
              q1 = std::move(qm);
              x1 = std::move(xm);
            } else {
              lo = mid;
            }
          }
          s = hi;
          q = std::move(q1);
          moved = std::move(x1);
        }
      }
      if (!feasible) {  // anchor: the recursion restarts from the rest pose with M^t
        q = directBones[static_cast<std::size_t>(t)];
        moved = y;
        fit.anchors[static_cast<std::size_t>(t)] = 1;
        s = -1.0;
      }
      fit.driftBlend[static_cast<std::size_t>(t)] = s;
    }
    source = fit.closedLoop ? std::move(moved) : target;
    fit.transforms[static_cast<std::size_t>(t)] = std::move(q);
    if (progress) progress(t + 1, k);
  }
  if (fit.model == SkinModel::Lbs && !fit.rigidBones())
    for (int sweep = 0; sweep < fit.refineSweeps; ++sweep) refineSweep(fit, targets, progress);
  if (fit.refineSweeps > 0 && !anchor.empty()) {
    // The sweeps lower the sequence's error but may lift single poses over the bound:
    // such a pose becomes an anchor (M^t), which also restarts the chain after it.
    Eigen::Matrix3Xd x = fit.rest;
    for (int t = 0; t < k; ++t) {
      const std::size_t ts = static_cast<std::size_t>(t);
      x = applyBones(fit, fit.fromRest(t) ? fit.rest : x, fit.transforms[ts]);
      if ((x - targets[ts]).squaredNorm() > bound2[ts]) {
        fit.transforms[ts] = directBones[ts];
        if (t > 0) fit.anchors[ts] = 1;  // pose 0 is from the rest pose anyway
        fit.driftBlend[ts] = t > 0 ? -1.0 : 0.0;
        x = anchor[ts];
      }
    }
  }
}
}  // namespace

SkinFit fitSkin(const Eigen::Matrix3Xd& rest, const std::vector<Eigen::Matrix3Xd>& targets, const SkinWeights& w,
                const FitOptions& options) {
  checkInputs(rest, targets, w);
  if (!(options.regularization >= 0) || !std::isfinite(options.regularization))
    throw InputError("skin fit", "regularization must be a finite value >= 0");
  SkinFit fit;
  fit.model = options.model;
  fit.method = options.method;
  fit.transformKind = options.model == SkinModel::Lbs ? options.transformKind : TransformKind::Rigid;
  fit.rigidSweeps = std::max(0, options.rigidSweeps);
  fit.threads = options.threads;
  fit.rest = rest;
  fit.weights = w;
  fit.regularization = options.regularization;
  fit.closedLoop = options.closedLoop;
  fit.refineSweeps = std::max(0, options.refineSweeps);
  if (!(options.driftBound >= 0) || !std::isfinite(options.driftBound))
    throw InputError("skin fit", "driftBound must be a finite value >= 0");
  fit.driftBound = options.method == FitMethod::PoseToPose && options.closedLoop ? options.driftBound : 0.0;
  fit.dqsIterations = options.dqsIterations >= 0
                          ? options.dqsIterations
                          : (options.method == FitMethod::RestPose || fit.driftBound > 0 ? 1 : 0);
  fitInto(fit, targets, options.progress, options.directTransforms);
  return fit;
}

SkinFit fitSkin(const MeshAnimation& anim, const SkinWeights& w, const FitOptions& options) {
  return fitSkin(anim.rest, anim.poses, w, options);
}

void refitTransforms(SkinFit& fit, const std::vector<Eigen::Matrix3Xd>& targets,
                     const std::function<void(int, int)>& progress) {
  checkInputs(fit.rest, targets, fit.weights);
  fitInto(fit, targets, progress);
}

Affine34 blendedTransform(const SkinFit& fit, const BonePose& bones, int vertex) {
  if (fit.model == SkinModel::Lbs) return blendMatrix(fit.weights, vertex, bones);
  return blendDualQuat(fit.weights, vertex, dualQuatsOf(bones)).toMatrix();
}

void forEachVertexTransform(const SkinFit& fit, const std::function<void(int, const std::vector<Affine34>&)>& f) {
  const int n = static_cast<int>(fit.rest.cols());
  std::vector<Affine34> tj(static_cast<std::size_t>(n), identityAffine());
  std::vector<DualQuat> oj(fit.model == SkinModel::Dqs ? static_cast<std::size_t>(n) : 0, DualQuat::identity());
  for (int t = 0; t < fit.poseCount(); ++t) {
    const BonePose& bones = fit.transforms[static_cast<std::size_t>(t)];
    if (fit.model == SkinModel::Lbs) {
      for (int j = 0; j < n; ++j) {
        const Affine34 b = blendMatrix(fit.weights, j, bones);
        // Eq. 4.9 (p2p): T_j^t = (sum_b w_bj Q_b^t) T_j^(t-1); eq. 4.2 (rest): T_j^t = sum_b w_bj M_b^t.
        // An anchor (SkinFit::anchors) restarts the recursion: T_j^t = sum_b w_bj Q_b^t.
        tj[static_cast<std::size_t>(j)] = fit.fromRest(t) ? b : compose(b, tj[static_cast<std::size_t>(j)]);
      }
    } else {
      const DualQuatPose dq = dualQuatsOf(bones);
      for (int j = 0; j < n; ++j) {
        const DualQuat b = blendDualQuat(fit.weights, j, dq);
        auto& o = oj[static_cast<std::size_t>(j)];
        // Eq. 4.10: O_j^t = DLB(Q^t) O_j^(t-1); eq. 4.11's I_j^t is its conjugate inverse,
        // so the sandwich O v I is the rigid map of the unit dual quaternion O.
        o = fit.fromRest(t) ? b : (b * o).normalized();
        tj[static_cast<std::size_t>(j)] = o.toMatrix();
      }
    }
    f(t, tj);
  }
}

std::vector<Eigen::Matrix3Xd> reproduce(const SkinFit& fit) {
  std::vector<Eigen::Matrix3Xd> out;
  out.reserve(static_cast<std::size_t>(fit.poseCount()));
  forEachVertexTransform(fit, [&](int, const std::vector<Affine34>& tj) {
    Eigen::Matrix3Xd p(3, fit.rest.cols());
    for (Eigen::Index j = 0; j < fit.rest.cols(); ++j) {
      const Affine34& m = tj[static_cast<std::size_t>(j)];
      p.col(j) = m.leftCols<3>() * fit.rest.col(j) + m.col(3);
    }
    out.push_back(std::move(p));
  });
  return out;
}

std::vector<Eigen::Matrix3Xd> reproduceSequential(const SkinFit& fit) {
  std::vector<Eigen::Matrix3Xd> out;
  Eigen::Matrix3Xd source = fit.rest;
  for (int t = 0; t < fit.poseCount(); ++t) {
    const BonePose& bones = fit.transforms[static_cast<std::size_t>(t)];
    Eigen::Matrix3Xd p = applyBones(fit, fit.fromRest(t) ? fit.rest : source, bones);
    source = p;
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace strata::anim
