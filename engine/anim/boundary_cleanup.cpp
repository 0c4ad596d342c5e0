#include "anim/boundary_cleanup.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "anim/mesh_animation.h"
#include "core/error.h"

namespace strata::anim {

BorderMeasure measureBorders(const Eigen::Matrix3Xi& faces, const Eigen::Matrix3Xd& rest, const Partition& p) {
  if (static_cast<Eigen::Index>(p.size()) != rest.cols())
    throw InputError("border measure", "partition has " + std::to_string(p.size()) + " labels for " +
                                           std::to_string(rest.cols()) + " vertices");
  BorderMeasure m;
  m.segments = labelCount(p);
  for (Eigen::Index f = 0; f < faces.cols(); ++f) {
    const int i[3] = {faces(0, f), faces(1, f), faces(2, f)};
    const Eigen::Vector3d x[3] = {rest.col(i[0]), rest.col(i[1]), rest.col(i[2])};
    const double a = 0.5 * (x[1] - x[0]).cross(x[2] - x[0]).norm();
    if (std::isfinite(a)) m.area += a;
    const int l[3] = {p[static_cast<std::size_t>(i[0])], p[static_cast<std::size_t>(i[1])],
                      p[static_cast<std::size_t>(i[2])]};
    if (l[0] == l[1] && l[1] == l[2]) continue;
    double len = 0;
    if (l[0] != l[1] && l[1] != l[2] && l[0] != l[2]) {
      const Eigen::Vector3d c = (x[0] + x[1] + x[2]) / 3.0;
      for (int e = 0; e < 3; ++e) len += (0.5 * (x[e] + x[(e + 1) % 3]) - c).norm();
    } else {
      // Two labels: the curve joins the midpoints of the two cut edges, i.e. half of the
      // uncut edge (the one joining the two equal labels).
      for (int e = 0; e < 3; ++e)
        if (l[e] == l[(e + 1) % 3]) len = 0.5 * (x[e] - x[(e + 1) % 3]).norm();
    }
    if (std::isfinite(len)) m.length += len;
  }
  return m;
}

Partition makeSegmentsConnected(const MeshGraph& g, const Partition& input, int minVertices, int* absorbed) {
  if (static_cast<int>(input.size()) != g.vertexCount)
    throw InputError("segment clean-up", "partition size does not match the mesh");
  Partition p = input;
  int count = 0;
  for (int round = 0; round < 64; ++round) {
    const Partition comp = equalLabelComponents(g, {&p});
    const int nc = labelCount(comp);
    std::vector<double> area(static_cast<std::size_t>(nc), 0.0);
    std::vector<int> size(static_cast<std::size_t>(nc), 0), label(static_cast<std::size_t>(nc), 0);
    for (int v = 0; v < g.vertexCount; ++v) {
      area[static_cast<std::size_t>(comp[static_cast<std::size_t>(v)])] += g.vertexArea[v];
      ++size[static_cast<std::size_t>(comp[static_cast<std::size_t>(v)])];
      label[static_cast<std::size_t>(comp[static_cast<std::size_t>(v)])] = p[static_cast<std::size_t>(v)];
    }
    // A label's main piece: its largest by area (ties: the lower component id).
    std::map<int, int> mainOf;
    std::map<int, int> labelSize;
    for (int c = 0; c < nc; ++c) {
      labelSize[label[static_cast<std::size_t>(c)]] += size[static_cast<std::size_t>(c)];
      auto it = mainOf.find(label[static_cast<std::size_t>(c)]);
      if (it == mainOf.end() || area[static_cast<std::size_t>(c)] > area[static_cast<std::size_t>(it->second)])
        mainOf[label[static_cast<std::size_t>(c)]] = c;
    }
    std::vector<char> orphan(static_cast<std::size_t>(nc), 0);
    bool any = false;
    for (int c = 0; c < nc; ++c) {
      const int l = label[static_cast<std::size_t>(c)];
      orphan[static_cast<std::size_t>(c)] = mainOf[l] != c || labelSize[l] < minVertices;
      any |= orphan[static_cast<std::size_t>(c)] != 0;
    }
    if (!any) break;
    // Shared edges of each orphan piece with each neighbouring label.
    std::vector<std::map<int, int>> shared(static_cast<std::size_t>(nc));
    for (const auto& [a, b] : g.edges) {
      const int ca = comp[static_cast<std::size_t>(a)], cb = comp[static_cast<std::size_t>(b)];
      if (ca == cb) continue;
      if (orphan[static_cast<std::size_t>(ca)]) ++shared[static_cast<std::size_t>(ca)][p[static_cast<std::size_t>(b)]];
      if (orphan[static_cast<std::size_t>(cb)]) ++shared[static_cast<std::size_t>(cb)][p[static_cast<std::size_t>(a)]];
    }
    // Smallest pieces first, one at a time against the labels as they are now.
    std::vector<int> order;
    for (int c = 0; c < nc; ++c)
      if (orphan[static_cast<std::size_t>(c)]) order.push_back(c);
    std::sort(order.begin(), order.end(), [&](int x, int y) {
      return area[static_cast<std::size_t>(x)] != area[static_cast<std::size_t>(y)]
                 ? area[static_cast<std::size_t>(x)] < area[static_cast<std::size_t>(y)]
                 : x < y;
    });
    std::vector<int> target(static_cast<std::size_t>(nc), -1);
    int nextLabel = *std::max_element(p.begin(), p.end()) + 1;
    bool changed = false;
    for (int c : order) {
      int best = -1, bestCount = 0;
      for (const auto& [l, cnt] : shared[static_cast<std::size_t>(c)])
        if (l != label[static_cast<std::size_t>(c)] && cnt > bestCount) {
          best = l;
          bestCount = cnt;
        }
      if (best < 0) {
        // No neighbouring label: a piece of its own (a separate mesh component), unless
        // it is its label's main piece already.
        if (mainOf[label[static_cast<std::size_t>(c)]] == c) continue;
        best = nextLabel++;
      }
      target[static_cast<std::size_t>(c)] = best;
    }
    for (int v = 0; v < g.vertexCount; ++v) {
      const int t = target[static_cast<std::size_t>(comp[static_cast<std::size_t>(v)])];
      if (t >= 0 && t != p[static_cast<std::size_t>(v)]) {
        p[static_cast<std::size_t>(v)] = t;
        changed = true;
      }
    }
    for (int c : order) count += target[static_cast<std::size_t>(c)] >= 0 ? 1 : 0;
    if (!changed) break;
  }
  if (absorbed) *absorbed = count;
  canonicalize(p);
  return p;
}

namespace {

using Motion = std::vector<Eigen::Matrix<double, 3, 4>>;  // per sampled pose

// Rigid motion (rest -> each sampled pose) of every label by Kabsch on its vertices.
std::vector<Motion> labelMotions(const MeshAnimation& anim, const Partition& p, int count,
                                 const std::vector<int>& poses) {
  const int n = anim.vertexCount();
  std::vector<int> size(static_cast<std::size_t>(count), 0);
  std::vector<Eigen::Vector3d> cs(static_cast<std::size_t>(count), Eigen::Vector3d::Zero());
  for (int v = 0; v < n; ++v) {
    ++size[static_cast<std::size_t>(p[static_cast<std::size_t>(v)])];
    cs[static_cast<std::size_t>(p[static_cast<std::size_t>(v)])] += anim.rest.col(v);
  }
  for (int l = 0; l < count; ++l) cs[static_cast<std::size_t>(l)] /= std::max(1, size[static_cast<std::size_t>(l)]);
  std::vector<Motion> out(static_cast<std::size_t>(count), Motion(poses.size()));
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Matrix3Xd& x = anim.poses[static_cast<std::size_t>(poses[i])];
    std::vector<Eigen::Vector3d> ct(static_cast<std::size_t>(count), Eigen::Vector3d::Zero());
    for (int v = 0; v < n; ++v) ct[static_cast<std::size_t>(p[static_cast<std::size_t>(v)])] += x.col(v);
    for (int l = 0; l < count; ++l) ct[static_cast<std::size_t>(l)] /= std::max(1, size[static_cast<std::size_t>(l)]);
    std::vector<Eigen::Matrix3d> h(static_cast<std::size_t>(count), Eigen::Matrix3d::Zero());
    for (int v = 0; v < n; ++v) {
      const auto l = static_cast<std::size_t>(p[static_cast<std::size_t>(v)]);
      h[l].noalias() += (anim.rest.col(v) - cs[l]) * (x.col(v) - ct[l]).transpose();
    }
    for (int l = 0; l < count; ++l) {
      const auto ll = static_cast<std::size_t>(l);
      Eigen::JacobiSVD<Eigen::Matrix3d> svd(h[ll], Eigen::ComputeFullU | Eigen::ComputeFullV);
      Eigen::Matrix3d vv = svd.matrixV();
      if ((vv * svd.matrixU().transpose()).determinant() < 0) vv.col(2) *= -1.0;
      Eigen::Matrix3d r = vv * svd.matrixU().transpose();
      if (!r.allFinite() || size[ll] < 3) r.setIdentity();
      out[ll][i].leftCols<3>() = r;
      out[ll][i].col(3) = ct[ll] - r * cs[ll];
    }
  }
  return out;
}

double motionError(const MeshAnimation& anim, const Motion& m, const std::vector<int>& poses, int v) {
  double e = 0;
  for (std::size_t i = 0; i < poses.size(); ++i)
    e += (m[i].leftCols<3>() * anim.rest.col(v) + m[i].col(3) - anim.poses[static_cast<std::size_t>(poses[i])].col(v))
             .squaredNorm();
  return e;
}

}  // namespace

Partition cleanSegmentBoundaries(const MeshAnimation& anim, const MeshGraph& g, const Partition& input,
                                 const BoundaryCleanupOptions& options, BoundaryCleanupReport* report) {
  if (static_cast<int>(input.size()) != anim.vertexCount() || g.vertexCount != anim.vertexCount())
    throw InputError("segment clean-up", "partition, mesh graph and animation sizes differ");
  if (options.iterations < 0 || !(options.smoothness >= 0) || !std::isfinite(options.smoothness))
    throw InputError("segment clean-up", "iterations must be >= 0 and smoothness a finite value >= 0");
  BoundaryCleanupReport rep;
  rep.before = measureBorders(anim.faces, anim.rest, input);
  int absorbed = 0;
  Partition p = makeSegmentsConnected(g, input, options.minVertices, &absorbed);
  rep.absorbedComponents += absorbed;
  BorderMeasure cur = measureBorders(anim.faces, anim.rest, p);
  std::vector<int> poses;
  const int k = anim.poseCount();
  const int ns = std::max(1, std::min(options.samplePoses, k));
  for (int i = 0; i < ns; ++i)
    poses.push_back(ns == 1 ? 0 : static_cast<int>((static_cast<long long>(i) * (k - 1)) / (ns - 1)));
  poses.erase(std::unique(poses.begin(), poses.end()), poses.end());
  const int n = anim.vertexCount();
  for (int it = 0; it < options.iterations; ++it) {
    const int count = labelCount(p);
    const std::vector<Motion> motion = labelMotions(anim, p, count, poses);
    double meanErr = 0;
    for (int v = 0; v < n; ++v)
      meanErr += motionError(anim, motion[static_cast<std::size_t>(p[static_cast<std::size_t>(v)])], poses, v);
    meanErr = std::max(meanErr / n, 1e-300);
    std::vector<int> size(static_cast<std::size_t>(count), 0);
    for (int l : p) ++size[static_cast<std::size_t>(l)];
    Partition next = p;
    int moved = 0;
    // Gauss-Seidel over the boundary vertices (labels updated in place, vertex order).
    for (int v = 0; v < n; ++v) {
      const int own = next[static_cast<std::size_t>(v)];
      int cand[16];
      int m = 0;
      cand[m++] = own;
      int degree = 0;
      g.forNeighbours(v, [&](int u) {
        ++degree;
        const int l = next[static_cast<std::size_t>(u)];
        bool in = false;
        for (int q = 0; q < m; ++q) in |= cand[q] == l;
        if (!in && m < 16) cand[m++] = l;
      });
      if (m == 1 || size[static_cast<std::size_t>(own)] <= options.minVertices) continue;
      double bestCost = std::numeric_limits<double>::infinity();
      int best = own;
      for (int q = 0; q < m; ++q) {
        int differ = 0;
        g.forNeighbours(v, [&](int u) { differ += next[static_cast<std::size_t>(u)] != cand[q] ? 1 : 0; });
        const double cost = motionError(anim, motion[static_cast<std::size_t>(cand[q])], poses, v) / meanErr +
                            options.smoothness * differ;
        if (cost < bestCost - 1e-12 || (q == 0 && cost <= bestCost)) {
          bestCost = cost;
          best = cand[q];
        }
      }
      if (best != own) {
        next[static_cast<std::size_t>(v)] = best;
        --size[static_cast<std::size_t>(own)];
        ++size[static_cast<std::size_t>(best)];
        ++moved;
      }
    }
    if (moved == 0) break;
    int abs2 = 0;
    next = makeSegmentsConnected(g, next, options.minVertices, &abs2);
    const BorderMeasure nm = measureBorders(anim.faces, anim.rest, next);
    ++rep.iterations;
    if (nm.length > cur.length) break;  // this round lengthened the border: undone, stop
    p = std::move(next);
    cur = nm;
    rep.moved += moved;
    rep.absorbedComponents += abs2;
  }
  rep.after = cur;
  if (report) *report = rep;
  return p;
}

}  // namespace strata::anim
