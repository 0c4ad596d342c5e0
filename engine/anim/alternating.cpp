#include "anim/alternating.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>

#include <Eigen/SVD>

#include "anim/parallel.h"
#include "anim/skin_error.h"
#include "core/error.h"

namespace strata::anim {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kMaxCandidates = 8;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Supports (bit masks over m candidates) with 1..kMaxInfluences members.
const std::vector<unsigned>& supportsOf(int m) {
  static const std::array<std::vector<unsigned>, kMaxCandidates + 1> table = [] {
    std::array<std::vector<unsigned>, kMaxCandidates + 1> t;
    for (int mm = 1; mm <= kMaxCandidates; ++mm)
      for (unsigned mask = 1; mask < (1u << mm); ++mask)
        if (__builtin_popcount(mask) <= kMaxInfluences) t[static_cast<std::size_t>(mm)].push_back(mask);
    return t;
  }();
  return table[static_cast<std::size_t>(m)];
}

// In-place Cholesky of an s x s SPD matrix (s <= 4, row-major 4x4 storage); false if not SPD.
bool cholesky4(double a[4][4], int s) {
  for (int i = 0; i < s; ++i) {
    for (int j = 0; j <= i; ++j) {
      double sum = a[i][j];
      for (int p = 0; p < j; ++p) sum -= a[i][p] * a[j][p];
      if (i == j) {
        if (!(sum > 0)) return false;
        a[i][i] = std::sqrt(sum);
      } else {
        a[i][j] = sum / a[j][j];
      }
    }
  }
  return true;
}

void choleskySolve4(const double l[4][4], int s, const double* b, double* x) {
  double y[4];
  for (int i = 0; i < s; ++i) {
    double sum = b[i];
    for (int p = 0; p < i; ++p) sum -= l[i][p] * y[p];
    y[i] = sum / l[i][i];
  }
  for (int i = s - 1; i >= 0; --i) {
    double sum = y[i];
    for (int p = i + 1; p < s; ++p) sum -= l[p][i] * x[p];
    x[i] = sum / l[i][i];
  }
}

// The sparse convex weight problem on fixed-size storage (no allocation): G m x m
// (row-major, kMaxCandidates wide). Writes x (m entries) and returns the objective.
double sparseConvex(const double g[kMaxCandidates][kMaxCandidates], const double* h, int m, double* xOut) {
  double maxDiag = 0;
  for (int i = 0; i < m; ++i) maxDiag = std::max(maxDiag, std::abs(g[i][i]));
  const double ridge = 1e-10 * std::max(maxDiag, 1e-300);
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < m; ++i) xOut[i] = 0;
  int bestIdx[4] = {0, 0, 0, 0};
  double bestX[4] = {1, 0, 0, 0};
  int bestS = 0;
  for (unsigned mask : supportsOf(m)) {
    int idx[4];
    int s = 0;
    for (int i = 0; i < m; ++i)
      if (mask & (1u << i)) idx[s++] = i;
    double x[4];
    if (s == 1) {
      x[0] = 1.0;
    } else {
      // Eq. 4.13-4.15 on the face S: min x^T G_S x - 2 h_S^T x with 1^T x = 1. KKT:
      // x = u - lambda v, u = G_S^-1 h_S, v = G_S^-1 1, lambda = (1^T u - 1) / (1^T v)
      // (the same minimiser as substituting x_last = 1 - sum of the others).
      double l[4][4], hs[4], ones[4] = {1, 1, 1, 1}, u[4], v[4];
      for (int a = 0; a < s; ++a) {
        hs[a] = h[idx[a]];
        for (int b = 0; b < s; ++b) l[a][b] = g[idx[a]][idx[b]];
        l[a][a] += ridge;
      }
      if (!cholesky4(l, s)) continue;
      choleskySolve4(l, s, hs, u);
      choleskySolve4(l, s, ones, v);
      double su = 0, sv = 0;
      for (int a = 0; a < s; ++a) {
        su += u[a];
        sv += v[a];
      }
      if (!(std::abs(sv) > 0)) continue;
      const double lambda = (su - 1.0) / sv;
      bool feasible = true;
      double sum = 0;
      for (int a = 0; a < s; ++a) {
        x[a] = u[a] - lambda * v[a];
        if (!(x[a] >= -1e-12)) feasible = false;
        x[a] = std::max(0.0, x[a]);
        sum += x[a];
      }
      if (!feasible || !(sum > 0)) continue;  // the optimum lies on another face
      for (int a = 0; a < s; ++a) x[a] /= sum;
    }
    double obj = 0;
    for (int a = 0; a < s; ++a) {
      obj -= 2.0 * h[idx[a]] * x[a];
      for (int b = 0; b < s; ++b) obj += x[a] * g[idx[a]][idx[b]] * x[b];
    }
    if (obj < best) {
      best = obj;
      bestS = s;
      for (int a = 0; a < s; ++a) {
        bestIdx[a] = idx[a];
        bestX[a] = x[a];
      }
    }
  }
  for (int a = 0; a < bestS; ++a) xOut[bestIdx[a]] = bestX[a];
  return best;
}

// order[0..m) = candidate indices by decreasing weight (stable insertion sort, m <= 8).
void sortByWeight(const double* x, int m, int* order) {
  for (int i = 0; i < m; ++i) {
    int p = i;
    while (p > 0 && x[order[p - 1]] < x[i]) {
      order[p] = order[p - 1];
      --p;
    }
    order[p] = i;
  }
}

struct Context {
  const Eigen::Matrix3Xd& rest;
  const std::vector<Eigen::Matrix3Xd>& targets;
  const AlternatingOptions& opt;
  int n = 0, k = 0, nb = 0;
  double radius = 1;
  std::vector<int> sample;  // poses used to rank candidate bones
};

double ermsOf(const Context& c, double err2) {
  return 1000.0 * std::sqrt(std::max(err2, 0.0)) / c.radius / std::sqrt(3.0 * c.n * c.k);
}

// Per-vertex squared errors of the current fit (any model).
std::vector<double> vertexErrors(const SkinFit& fit, const std::vector<Eigen::Matrix3Xd>& targets, int threads) {
  const int k = fit.poseCount();
  const int n = static_cast<int>(fit.rest.cols());
  std::vector<Eigen::VectorXd> perPose(static_cast<std::size_t>(k));
  parallelFor(k, threads, [&](int t) {
    const Eigen::Matrix3Xd y = applyBones(fit, fit.rest, fit.transforms[static_cast<std::size_t>(t)]);
    perPose[static_cast<std::size_t>(t)] = (y - targets[static_cast<std::size_t>(t)]).colwise().squaredNorm();
  });
  std::vector<double> e(static_cast<std::size_t>(n), 0.0);
  for (const auto& p : perPose)
    for (int j = 0; j < n; ++j) e[static_cast<std::size_t>(j)] += p[j];
  return e;
}

// Transform step: every pose's bones improved for the current weights (exact block
// minimisations or accepted-only-if-better steps: the error never rises).
void transformStep(SkinFit& fit, const Context& c) {
  const BoneMembers members = fit.model == SkinModel::Lbs ? boneMembers(fit.weights) : BoneMembers{};
  parallelFor(c.k, c.opt.threads, [&](int t) {
    BonePose& bones = fit.transforms[static_cast<std::size_t>(t)];
    const Eigen::Matrix3Xd& target = c.targets[static_cast<std::size_t>(t)];
    if (fit.model == SkinModel::Dqs) {
      refineDqsBones(fit.rest, target, fit.weights, bones, c.opt.dqsIterations, fit.regularization);
    } else if (fit.transformKind == TransformKind::Rigid) {
      refineRigidLbsBones(fit.rest, target, fit.weights, bones, c.opt.rigidSweeps, members);
    } else {
      // The all-bones linear least squares (its exact minimiser; Tikhonov toward the
      // current bones, 1e-9 relative).
      bones = fitAffineBones(fit.rest, target, fit.weights, fit.regularization, bones);
    }
  });
}

// Weight step: per vertex the best convex weights with <= 4 non-zeros among its
// candidates, kept only when they lower the vertex's error (vertices are independent for
// fixed transforms, so the total never rises). Returns the per-vertex squared errors.
std::vector<double> weightStep(SkinFit& fit, const Context& c) {
  const int n = c.n, k = c.k, nb = c.nb;
  const bool dqs = fit.model == SkinModel::Dqs;
  const int wanted = std::clamp(c.opt.candidates, kMaxInfluences, kMaxCandidates);
  std::vector<DualQuatPose> dq;
  if (dqs)
    for (const auto& bones : fit.transforms) dq.push_back(toDualQuats(bones));
  std::vector<double> err(static_cast<std::size_t>(n), 0.0);
  SkinWeights& w = fit.weights;
  const int chunk = 64;
  const int chunks = (n + chunk - 1) / chunk;
  parallelFor(chunks, c.opt.threads, [&](int ci) {
    std::vector<std::pair<double, int>> score(static_cast<std::size_t>(nb));
    for (int j = ci * chunk; j < std::min(n, (ci + 1) * chunk); ++j) {
      const Eigen::Vector3d s = fit.rest.col(j);
      int cand[kMaxCandidates];
      double x0[kMaxCandidates] = {};
      int m = 0;
      for (int a = 0; a < kMaxInfluences; ++a) {
        if (!(w.weight(a, j) > 0)) continue;
        int at = -1;
        for (int q = 0; q < m; ++q)
          if (cand[q] == w.bone(a, j)) at = q;
        if (at < 0) {
          at = m;
          cand[m++] = w.bone(a, j);
        }
        x0[at] += w.weight(a, j);
      }
      // Rank the other bones by how well their own motion predicts the vertex.
      int others = 0;
      for (int b = 0; b < nb; ++b) {
        bool in = false;
        for (int q = 0; q < m; ++q) in |= cand[q] == b;
        if (in) continue;
        double e = 0;
        for (int t : c.sample) {
          const Affine34& mt = fit.transforms[static_cast<std::size_t>(t)][static_cast<std::size_t>(b)];
          e += (mt.leftCols<3>() * s + mt.col(3) - c.targets[static_cast<std::size_t>(t)].col(j)).squaredNorm();
        }
        score[static_cast<std::size_t>(others++)] = {e, b};
      }
      const int extra = std::min(others, wanted - m);
      std::partial_sort(score.begin(), score.begin() + extra, score.begin() + others);
      for (int q = 0; q < extra; ++q) cand[m++] = score[static_cast<std::size_t>(q)].second;
      // Gram matrix of the columns a_b = stack_t M_b^t s_j (eq. 4.14's A; for DQS each
      // bone's rigid map, the linearisation of eq. 4.17).
      double g[kMaxCandidates][kMaxCandidates] = {};
      double h[kMaxCandidates] = {};
      double cc = 0;
      for (int t = 0; t < k; ++t) {
        const BonePose& bones = fit.transforms[static_cast<std::size_t>(t)];
        const Eigen::Vector3d v = c.targets[static_cast<std::size_t>(t)].col(j);
        Eigen::Vector3d p[kMaxCandidates];
        for (int a = 0; a < m; ++a) {
          const Affine34& mt = bones[static_cast<std::size_t>(cand[a])];
          p[a] = mt.leftCols<3>() * s + mt.col(3);
        }
        for (int a = 0; a < m; ++a) {
          h[a] += p[a].dot(v);
          for (int b = a; b < m; ++b) g[a][b] += p[a].dot(p[b]);
        }
        cc += v.squaredNorm();
      }
      for (int a = 0; a < m; ++a)
        for (int b = 0; b < a; ++b) g[a][b] = g[b][a];
      double obj0 = 0;
      for (int a = 0; a < m; ++a) {
        obj0 -= 2.0 * h[a] * x0[a];
        for (int b = 0; b < m; ++b) obj0 += x0[a] * g[a][b] * x0[b];
      }
      double x1[kMaxCandidates];
      const double obj1 = sparseConvex(g, h, m, x1);
      double e0 = obj0 + cc, e1 = obj1 + cc;
      if (dqs) {  // judge by the real DQS error (the Gram form is its linearisation)
        auto dqsError = [&](const double* x) {
          double e = 0;
          DualQuat q[kMaxInfluences];
          double wt[kMaxInfluences];
          int order[kMaxCandidates];
          sortByWeight(x, m, order);
          for (int t = 0; t < k; ++t) {
            int cnt = 0;
            for (int a = 0; a < m && cnt < kMaxInfluences; ++a)
              if (x[order[a]] > 0) {
                q[cnt] = dq[static_cast<std::size_t>(t)][static_cast<std::size_t>(cand[order[a]])];
                wt[cnt++] = x[order[a]];
              }
            e += (blendDualQuats(q, wt, cnt).transformPoint(s) - c.targets[static_cast<std::size_t>(t)].col(j))
                     .squaredNorm();
          }
          return e;
        };
        e0 = dqsError(x0);
        e1 = std::isfinite(obj1) ? dqsError(x1) : std::numeric_limits<double>::infinity();
      }
      const bool accept = std::isfinite(e1) && e1 < e0;
      const double* x = accept ? x1 : x0;
      err[static_cast<std::size_t>(j)] = std::max(accept ? e1 : e0, 0.0);
      if (!accept) continue;
      // Slots by weight (slot 0 = the dominant bone, the DQS pivot); zero slots keep the
      // next candidates (for later weight corrections).
      int order[kMaxCandidates];
      sortByWeight(x, m, order);
      for (int a = 0; a < kMaxInfluences; ++a) {
        if (a < m) {
          w.bone(a, j) = cand[order[a]];
          w.weight(a, j) = x[order[a]];
        } else {
          w.bone(a, j) = cand[order[0]];
          w.weight(a, j) = 0.0;
        }
      }
    }
  });
  return err;
}

struct BoneStats {
  std::vector<int> dominated;
  std::vector<Eigen::Vector3d> sum;
  std::vector<Eigen::Matrix3d> moment;
};

BoneStats boneStats(const SkinFit& fit) {
  const int nb = fit.boneCount();
  BoneStats st;
  st.dominated.assign(static_cast<std::size_t>(nb), 0);
  st.sum.assign(static_cast<std::size_t>(nb), Eigen::Vector3d::Zero());
  st.moment.assign(static_cast<std::size_t>(nb), Eigen::Matrix3d::Zero());
  for (int j = 0; j < fit.weights.vertexCount(); ++j) {
    const auto b = static_cast<std::size_t>(fit.weights.bone(fit.weights.dominantSlot(j), j));
    const Eigen::Vector3d s = fit.rest.col(j);
    ++st.dominated[b];
    st.sum[b] += s;
    st.moment[b].noalias() += s * s.transpose();
  }
  return st;
}

}  // namespace

double solveSparseConvexWeights(const Eigen::MatrixXd& g, const Eigen::VectorXd& h, Eigen::VectorXd& x) {
  const int m = static_cast<int>(h.size());
  if (m <= 0 || m > kMaxCandidates || g.rows() != m || g.cols() != m)
    throw InputError("sparse convex weights", "supports 1 to 8 unknowns, got " + std::to_string(m));
  double gg[kMaxCandidates][kMaxCandidates] = {};
  double hh[kMaxCandidates] = {};
  for (int a = 0; a < m; ++a) {
    hh[a] = h[a];
    for (int b = 0; b < m; ++b) gg[a][b] = g(a, b);
  }
  double xx[kMaxCandidates];
  const double obj = sparseConvex(gg, hh, m, xx);
  x = Eigen::Map<Eigen::VectorXd>(xx, m);
  return obj;
}

std::vector<int> unsoundBones(const SkinFit& fit, int minBoneVertices, double duplicateTolerance) {
  const int nb = fit.boneCount();
  const int n = static_cast<int>(fit.rest.cols());
  const int minV = minBoneVertices > 0 ? minBoneVertices : std::max(4, n / (20 * std::max(nb, 1)));
  const BoneStats st = boneStats(fit);
  std::vector<char> bad(static_cast<std::size_t>(nb), 0);
  for (int b = 0; b < nb; ++b) bad[static_cast<std::size_t>(b)] = st.dominated[static_cast<std::size_t>(b)] < minV;
  // Redundancy: RMS over poses and over the two bones' dominated vertices of
  // |M_b x - M_c x|, from the vertices' mean and covariance (exact for affine maps).
  const double radius = std::max(boundingSphere(fit.rest).radius, 1e-300);
  const double tol2 = std::pow(duplicateTolerance * radius, 2);
  for (int b = 0; b < nb; ++b)
    for (int c = b + 1; c < nb; ++c) {
      if (bad[static_cast<std::size_t>(b)] || bad[static_cast<std::size_t>(c)]) continue;
      const double cnt = st.dominated[static_cast<std::size_t>(b)] + st.dominated[static_cast<std::size_t>(c)];
      const Eigen::Vector3d mu = (st.sum[static_cast<std::size_t>(b)] + st.sum[static_cast<std::size_t>(c)]) / cnt;
      const Eigen::Matrix3d cov =
          (st.moment[static_cast<std::size_t>(b)] + st.moment[static_cast<std::size_t>(c)]) / cnt - mu * mu.transpose();
      double d2 = 0;
      for (const auto& bones : fit.transforms) {
        const Affine34 dm = bones[static_cast<std::size_t>(b)] - bones[static_cast<std::size_t>(c)];
        const Eigen::Matrix3d dr = dm.leftCols<3>();
        d2 += (dr * mu + dm.col(3)).squaredNorm() + (dr * cov * dr.transpose()).trace();
        if (d2 > tol2 * static_cast<double>(fit.poseCount())) break;
      }
      if (d2 / std::max(fit.poseCount(), 1) < tol2) {
        const int smaller =
            st.dominated[static_cast<std::size_t>(b)] < st.dominated[static_cast<std::size_t>(c)] ? b : c;
        bad[static_cast<std::size_t>(smaller)] = 1;
      }
    }
  std::vector<int> out;
  for (int b = 0; b < nb; ++b)
    if (bad[static_cast<std::size_t>(b)]) out.push_back(b);
  return out;
}

namespace {

// Rigid motion (rest -> every pose) of a vertex set by Kabsch.
std::vector<Affine34> rigidMotion(const Context& c, const std::vector<int>& verts, const std::vector<int>& poses) {
  std::vector<Affine34> out;
  Eigen::Vector3d cs = Eigen::Vector3d::Zero();
  for (int j : verts) cs += c.rest.col(j);
  cs /= static_cast<double>(verts.size());
  for (int t : poses) {
    const Eigen::Matrix3Xd& tg = c.targets[static_cast<std::size_t>(t)];
    Eigen::Vector3d ct = Eigen::Vector3d::Zero();
    for (int j : verts) ct += tg.col(j);
    ct /= static_cast<double>(verts.size());
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    for (int j : verts) h.noalias() += (c.rest.col(j) - cs) * (tg.col(j) - ct).transpose();
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d v = svd.matrixV();
    if ((v * svd.matrixU().transpose()).determinant() < 0) v.col(2) *= -1.0;
    Eigen::Matrix3d r = v * svd.matrixU().transpose();
    if (!r.allFinite()) r.setIdentity();
    Affine34 m;
    m.leftCols<3>() = r;
    m.col(3) = ct - r * cs;
    out.push_back(m);
  }
  return out;
}

double motionError(const Context& c, const std::vector<Affine34>& motion, const std::vector<int>& poses, int j) {
  double e = 0;
  for (std::size_t i = 0; i < poses.size(); ++i)
    e += (motion[i].leftCols<3>() * c.rest.col(j) + motion[i].col(3) -
          c.targets[static_cast<std::size_t>(poses[i])].col(j))
             .squaredNorm();
  return e;
}

// Re-initialises bone u: its vertices go to their other bones (or the best-predicting
// bone), then the worst-fitting bone (largest summed error of the vertices it dominates)
// is split in two by rigid 2-means on the trajectories; one half becomes bone u.
// Returns false when no bone can be split.
// Frees bone u: its weight goes to the vertex's other bones (renormalised); a vertex whose
// only bone was u goes to the bone whose own motion predicts its trajectory best. No slot
// names u afterwards.
void freeBone(SkinFit& fit, const Context& c, int u) {
  SkinWeights& w = fit.weights;
  const int n = c.n;
  for (int j = 0; j < n; ++j) {
    double freed = 0;
    for (int a = 0; a < kMaxInfluences; ++a)
      if (w.bone(a, j) == u && w.weight(a, j) > 0) {
        freed += w.weight(a, j);
        w.weight(a, j) = 0;
      }
    if (freed == 0) continue;
    const double rest = w.weight.col(j).sum();
    if (rest > 0) {
      w.weight.col(j) /= rest;
    } else {  // u was its only bone: the bone whose own motion predicts it best
      double best = std::numeric_limits<double>::infinity();
      int bb = u == 0 ? 1 : 0;
      for (int b = 0; b < c.nb; ++b) {
        if (b == u) continue;
        double e = 0;
        for (int t : c.sample) {
          const Affine34& mt = fit.transforms[static_cast<std::size_t>(t)][static_cast<std::size_t>(b)];
          e += (mt.leftCols<3>() * c.rest.col(j) + mt.col(3) - c.targets[static_cast<std::size_t>(t)].col(j))
                   .squaredNorm();
        }
        if (e < best) {
          best = e;
          bb = b;
        }
      }
      w.bone(0, j) = bb;
      w.weight(0, j) = 1.0;
    }
    for (int a = 0; a < kMaxInfluences; ++a)
      if (w.bone(a, j) == u) w.bone(a, j) = w.bone(w.dominantSlot(j), j);
  }
}

bool reinitialiseBone(SkinFit& fit, const Context& c, int u, const std::vector<double>& vertexErr,
                      std::vector<char>& splitThisRound, std::string& note) {
  SkinWeights& w = fit.weights;
  const int n = c.n;
  // 1. Free bone u.
  freeBone(fit, c, u);
  // 2. The worst-fitting bone.
  std::vector<double> boneErr(static_cast<std::size_t>(c.nb), 0.0);
  std::vector<std::vector<int>> dominated(static_cast<std::size_t>(c.nb));
  for (int j = 0; j < n; ++j) {
    const int b = w.bone(w.dominantSlot(j), j);
    boneErr[static_cast<std::size_t>(b)] += vertexErr[static_cast<std::size_t>(j)];
    dominated[static_cast<std::size_t>(b)].push_back(j);
  }
  int worst = -1;
  for (int b = 0; b < c.nb; ++b) {
    if (b == u || splitThisRound[static_cast<std::size_t>(b)] || dominated[static_cast<std::size_t>(b)].size() < 8)
      continue;
    if (worst < 0 || boneErr[static_cast<std::size_t>(b)] > boneErr[static_cast<std::size_t>(worst)]) worst = b;
  }
  if (worst < 0) return false;
  splitThisRound[static_cast<std::size_t>(worst)] = 1;
  splitThisRound[static_cast<std::size_t>(u)] = 1;
  const std::vector<int>& d = dominated[static_cast<std::size_t>(worst)];
  // 3. Split: seed = its worst-fitted vertex; first half = the |D|/2 vertices nearest to it
  // in the rest pose; then rigid 2-means on the sampled trajectories.
  int seed = d.front();
  for (int j : d)
    if (vertexErr[static_cast<std::size_t>(j)] > vertexErr[static_cast<std::size_t>(seed)]) seed = j;
  std::vector<std::pair<double, int>> byDist;
  for (int j : d) byDist.push_back({(c.rest.col(j) - c.rest.col(seed)).squaredNorm(), j});
  std::sort(byDist.begin(), byDist.end());
  std::vector<char> inB(static_cast<std::size_t>(n), 0);
  for (std::size_t i = 0; i < byDist.size() / 2; ++i) inB[static_cast<std::size_t>(byDist[i].second)] = 1;
  for (int round = 0; round < 4; ++round) {
    std::vector<int> a, b;
    for (int j : d) (inB[static_cast<std::size_t>(j)] ? b : a).push_back(j);
    if (a.size() < 3 || b.size() < 3) break;
    const auto ma = rigidMotion(c, a, c.sample), mb = rigidMotion(c, b, c.sample);
    bool changed = false;
    for (int j : d) {
      const char nbv = motionError(c, mb, c.sample, j) < motionError(c, ma, c.sample, j) ? 1 : 0;
      changed |= nbv != inB[static_cast<std::size_t>(j)];
      inB[static_cast<std::size_t>(j)] = nbv;
    }
    if (!changed) break;
  }
  std::vector<int> a, b;
  for (int j : d) (inB[static_cast<std::size_t>(j)] ? b : a).push_back(j);
  if (a.size() < 3 || b.size() < 3) {  // 2-means collapsed: plain halves by distance
    a.clear();
    b.clear();
    for (std::size_t i = 0; i < byDist.size(); ++i) (i < byDist.size() / 2 ? b : a).push_back(byDist[i].second);
  }
  std::vector<int> all(static_cast<std::size_t>(c.k));
  std::iota(all.begin(), all.end(), 0);
  const auto mb = rigidMotion(c, b, all);
  for (int t = 0; t < c.k; ++t) {
    Affine34 m = mb[static_cast<std::size_t>(t)];
    fit.transforms[static_cast<std::size_t>(t)][static_cast<std::size_t>(u)] = m;
  }
  for (int j : b) {  // the split-off half follows bone u rigidly; the weight step blends it
    w.weight.col(j).setZero();
    w.bone.col(j).setConstant(u);
    w.weight(0, j) = 1.0;
    w.bone(1, j) = worst;
  }
  note += " split bone " + std::to_string(worst) + " (" + std::to_string(d.size()) + " vertices) into bones " +
          std::to_string(worst) + " and " + std::to_string(u) + ";";
  return true;
}

}  // namespace

SkinFit fitAlternating(const Eigen::Matrix3Xd& rest, const std::vector<Eigen::Matrix3Xd>& targets,
                       const SkinWeights& initial, const AlternatingOptions& options, AlternatingReport* report) {
  if (!(options.tolerance >= 0) || !std::isfinite(options.tolerance))
    throw InputError("alternating fit", "tolerance must be a finite value >= 0");
  if (options.maxIterations < 0) throw InputError("alternating fit", "maxIterations must be >= 0");
  const auto t0 = Clock::now();
  AlternatingReport localReport;
  AlternatingReport& rep = report ? *report : localReport;
  rep = {};
  FitOptions fo;
  fo.model = options.model;
  fo.method = FitMethod::RestPose;
  fo.transformKind = options.transformKind;
  fo.threads = options.threads;
  fo.rigidSweeps = std::max(options.rigidSweeps, 1);
  fo.dqsIterations = std::max(options.dqsIterations, 1);
  SkinFit fit = fitSkin(rest, targets, initial, fo);  // validates the inputs
  fit.rigidSweeps = fo.rigidSweeps;

  Context c{rest, targets, options};
  c.n = static_cast<int>(rest.cols());
  c.k = static_cast<int>(targets.size());
  c.nb = initial.boneCount;
  c.radius = std::max(boundingSphere(rest).radius, 1e-300);
  for (int i = 0; i < std::min(options.samplePoses, c.k); ++i)
    c.sample.push_back(
        static_cast<int>((static_cast<long long>(i) * (c.k - 1)) / std::max(1, options.samplePoses - 1)));
  if (c.sample.empty() || options.samplePoses >= c.k) {
    c.sample.resize(static_cast<std::size_t>(c.k));
    std::iota(c.sample.begin(), c.sample.end(), 0);
  }
  c.sample.erase(std::unique(c.sample.begin(), c.sample.end()), c.sample.end());

  std::vector<double> vErr = vertexErrors(fit, targets, options.threads);
  double err = std::accumulate(vErr.begin(), vErr.end(), 0.0);
  rep.erms.push_back(ermsOf(c, err));
  if (options.progress) options.progress(0, rep.erms.back(), secondsSince(t0), "initial fit");

  const int minV = options.minBoneVertices;
  bool reinitAllowed = options.maxReinitialisations > 0;
  // Snapshot before a re-initialisation: undone if the iteration after it ends higher.
  struct Snapshot {
    SkinWeights weights;
    std::vector<BonePose> transforms;
    std::vector<double> vErr;
    double err;
    int count;
  };
  std::unique_ptr<Snapshot> snap;
  auto tryReinit = [&](std::string& note) {
    if (!reinitAllowed || rep.reinitialised >= options.maxReinitialisations) return false;
    const std::vector<int> bad = unsoundBones(fit, minV, options.duplicateTolerance);
    if (bad.empty()) return false;
    snap = std::make_unique<Snapshot>(Snapshot{fit.weights, fit.transforms, vErr, err, 0});
    std::vector<char> splitThisRound(static_cast<std::size_t>(c.nb), 0);
    int done = 0;
    for (int u : bad) {
      if (rep.reinitialised >= options.maxReinitialisations) break;
      if (!reinitialiseBone(fit, c, u, vErr, splitThisRound, note)) break;
      ++rep.reinitialised;
      ++done;
    }
    if (done == 0) {
      snap.reset();
      return false;
    }
    snap->count = done;
    rep.events.push_back("re-initialised " + std::to_string(done) + " bone(s):" + note);
    return true;
  };
  {
    std::string note;
    tryReinit(note);
  }
  for (int it = 1; it <= options.maxIterations; ++it) {
    transformStep(fit, c);
    vErr = weightStep(fit, c);
    const double next = std::accumulate(vErr.begin(), vErr.end(), 0.0);
    std::string note;
    if (snap && next > snap->err) {  // the re-initialisation did not pay: undo it
      fit.weights = std::move(snap->weights);
      fit.transforms = std::move(snap->transforms);
      vErr = std::move(snap->vErr);
      snap.reset();
      ++rep.rolledBack;
      reinitAllowed = false;
      rep.events.push_back("iteration " + std::to_string(it) + ": a re-initialisation raised the error; undone");
      note = "re-initialisation undone;";
      rep.iterations = it;
      rep.erms.push_back(ermsOf(c, err));
      if (options.progress) options.progress(it, rep.erms.back(), secondsSince(t0), note);
      continue;
    }
    const bool afterReinit = snap != nullptr;
    snap.reset();
    const double rel = err > 0 ? (err - next) / err : 0.0;
    err = next;
    rep.iterations = it;
    rep.erms.push_back(ermsOf(c, err));
    const bool reinit = tryReinit(note);
    if (options.progress) options.progress(it, rep.erms.back(), secondsSince(t0), note);
    if (!reinit && !afterReinit && rel < options.tolerance) {
      rep.converged = true;
      break;
    }
  }
  if (snap) {  // a re-initialisation after the last iteration: not evaluated, undo it
    fit.weights = std::move(snap->weights);
    fit.transforms = std::move(snap->transforms);
    rep.reinitialised -= snap->count;
    snap.reset();
  }
  // Sound-bone finishing: no degenerate or redundant bone is left at the end. For each
  // unsound bone u: its vertices go to their other (best-predicting) bones, and the worst-
  // fitting bone is split into u (reinitialiseBone), then re-fitted by `finishIterations`
  // full alternation iterations; the result is kept only if its error is not above the
  // error before and it has fewer unsound bones. The three worst-fitting bones are tried
  // in turn. If none gives a sound split, bone u is removed (its vertices merged into
  // their other bones, the rest re-fitted the same way) and the bone count drops; that is
  // the only step allowed to raise the error, and the report says so.
  rep.errBeforeFinish = rep.erms.back();
  auto refit = [&](SkinFit& f, std::vector<double>& fe) {
    for (int i = 0; i < std::max(options.finishIterations, 1); ++i) {
      transformStep(f, c);
      fe = weightStep(f, c);
    }
    return std::accumulate(fe.begin(), fe.end(), 0.0);
  };
  for (int round = 0; options.finishSoundBones && round < options.maxReinitialisations; ++round) {
    const std::vector<int> bad = unsoundBones(fit, minV, options.duplicateTolerance);
    if (bad.empty()) break;
    const int u = bad.front();
    std::vector<char> tried(static_cast<std::size_t>(c.nb), 0);
    bool fixed = false;
    std::unique_ptr<SkinFit> best;
    std::vector<double> bestV;
    double bestErr = 0;
    std::string bestNote;
    for (int attempt = 0; attempt < 3; ++attempt) {
      SkinFit trial = fit;
      std::vector<char> exclude = tried;
      std::string note;
      if (!reinitialiseBone(trial, c, u, vErr, exclude, note)) break;
      for (int b = 0; b < c.nb; ++b)  // the bone just split is not tried again
        if (exclude[static_cast<std::size_t>(b)] && b != u) tried[static_cast<std::size_t>(b)] = 1;
      std::vector<double> tv;
      const double terr = refit(trial, tv);
      const auto trialBad = unsoundBones(trial, minV, options.duplicateTolerance);
      if (trialBad.size() < bad.size() && (!best || terr < bestErr)) {
        best = std::make_unique<SkinFit>(std::move(trial));
        bestV = std::move(tv);
        bestErr = terr;
        bestNote = note;
      }
      if (best && bestErr <= err) break;
    }
    // The best sound split is above the error before: continue its alternation (the
    // stopping rule of the main loop, at most finishMaxIterations more) while it is.
    for (int i = 0; best && bestErr > err && i < options.finishMaxIterations; ++i) {
      transformStep(*best, c);
      std::vector<double> tv = weightStep(*best, c);
      const double terr = std::accumulate(tv.begin(), tv.end(), 0.0);
      const double rel = bestErr > 0 ? (bestErr - terr) / bestErr : 0.0;
      bestErr = terr;
      bestV = std::move(tv);
      if (rel < options.tolerance) break;
    }
    if (best && bestErr <= err && unsoundBones(*best, minV, options.duplicateTolerance).size() < bad.size()) {
      fit = std::move(*best);
      vErr = std::move(bestV);
      err = bestErr;
      ++rep.reinitialised;
      rep.events.push_back("finishing: bone " + std::to_string(u) + " re-initialised:" + bestNote);
      fixed = true;
    }
    if (fixed) {
      ++rep.finishSteps;
      rep.erms.push_back(ermsOf(c, err));
      if (options.progress)
        options.progress(rep.iterations, rep.erms.back(), secondsSince(t0),
                         "finishing: sound split of bone " + std::to_string(u));
      continue;
    }
    // No sound split: remove bone u, renumber the bones above it.
    freeBone(fit, c, u);
    SkinWeights& w = fit.weights;
    for (int j = 0; j < c.n; ++j)
      for (int a = 0; a < kMaxInfluences; ++a) {
        int& b = w.bone(a, j);
        if (b == u) {
          b = w.bone(w.dominantSlot(j), j);
          w.weight(a, j) = 0.0;
        }
      }
    for (int j = 0; j < c.n; ++j)
      for (int a = 0; a < kMaxInfluences; ++a)
        if (w.bone(a, j) > u) --w.bone(a, j);
    --w.boneCount;
    for (auto& bones : fit.transforms) bones.erase(bones.begin() + u);
    --c.nb;
    err = refit(fit, vErr);
    ++rep.removed;
    ++rep.finishSteps;
    rep.events.push_back("finishing: no sound split for bone " + std::to_string(u) + "; removed");
    std::string stepNote = "finishing: bone " + std::to_string(u) + " removed";
    // Grow back: a new bone split off the worst-fitting bone (three worst tried), kept only
    // if the error does not rise and no bone becomes unsound.
    const std::size_t badNow = unsoundBones(fit, minV, options.duplicateTolerance).size();
    std::vector<char> triedGrow(static_cast<std::size_t>(c.nb + 1), 0);
    for (int attempt = 0; attempt < 3; ++attempt) {
      SkinFit trial = fit;
      ++trial.weights.boneCount;
      for (std::size_t t = 0; t < trial.transforms.size(); ++t)
        trial.transforms[t].push_back(fit.transforms[t].front());
      ++c.nb;
      std::vector<char> exclude = triedGrow;
      std::string note;
      const bool split = reinitialiseBone(trial, c, c.nb - 1, vErr, exclude, note);
      for (int b = 0; b < c.nb - 1; ++b)
        if (exclude[static_cast<std::size_t>(b)]) triedGrow[static_cast<std::size_t>(b)] = 1;
      std::vector<double> tv;
      const double terr = split ? refit(trial, tv) : 0.0;
      if (split && terr <= err && unsoundBones(trial, minV, options.duplicateTolerance).size() <= badNow) {
        fit = std::move(trial);
        vErr = std::move(tv);
        err = terr;
        --rep.removed;
        rep.events.push_back("finishing: bone " + std::to_string(c.nb - 1) + " added:" + note);
        stepNote += ", bone " + std::to_string(c.nb - 1) + " added by a split";
        break;
      }
      --c.nb;
      if (!split) break;
    }
    // One entry for the removal (and the grow-back, if one was kept): without a kept
    // grow-back this is the one step that may raise the error.
    rep.erms.push_back(ermsOf(c, err));
    if (options.progress)
      options.progress(rep.iterations, rep.erms.back(), secondsSince(t0),
                       stepNote + " (" + std::to_string(c.nb) + " bones)");
  }
  rep.bones = c.nb;
  rep.degenerateLeft = static_cast<int>(unsoundBones(fit, minV, options.duplicateTolerance).size());
  return fit;
}

}  // namespace strata::anim
