#include "anim/bones.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <sstream>

#include "anim/corrections.h"
#include "core/error.h"

namespace strata::anim {
namespace fs = std::filesystem;

std::vector<std::vector<int>> vertexNeighbours(const Eigen::Matrix3Xi& faces, int n) {
  std::vector<std::vector<int>> nb(static_cast<std::size_t>(n));
  for (Eigen::Index f = 0; f < faces.cols(); ++f)
    for (int e = 0; e < 3; ++e) {
      const int a = faces(e, f), b = faces((e + 1) % 3, f);
      nb[static_cast<std::size_t>(a)].push_back(b);
      nb[static_cast<std::size_t>(b)].push_back(a);
    }
  for (auto& v : nb) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  }
  return nb;
}

namespace {

std::vector<int> samplePoseIndices(int poses, int wanted) {
  std::vector<int> idx;
  if (wanted <= 0 || wanted >= poses) {
    idx.resize(static_cast<std::size_t>(poses));
    std::iota(idx.begin(), idx.end(), 0);
    return idx;
  }
  for (int i = 0; i < wanted; ++i)
    idx.push_back(static_cast<int>((static_cast<long long>(i) * (poses - 1)) / std::max(1, wanted - 1)));
  idx.erase(std::unique(idx.begin(), idx.end()), idx.end());
  return idx;
}

SkinWeights labelWeights(const std::vector<int>& label, int count) {
  SkinWeights w;
  w.resize(static_cast<int>(label.size()), count);
  for (std::size_t j = 0; j < label.size(); ++j) {
    w.bone(0, static_cast<Eigen::Index>(j)) = label[j];
    w.weight(0, static_cast<Eigen::Index>(j)) = 1.0;
  }
  return w;
}

// One rigid motion per label and sampled pose (rest -> pose).
std::vector<BonePose> labelMotions(const MeshAnimation& a, const std::vector<int>& label, int count,
                                   const std::vector<int>& poses, double reg) {
  const SkinWeights w = labelWeights(label, count);
  std::vector<BonePose> m;
  for (int p : poses) m.push_back(fitRigidBones(a.rest, a.poses[static_cast<std::size_t>(p)], w, reg));
  return m;
}

double trajectoryError(const MeshAnimation& a, const std::vector<BonePose>& motions, const std::vector<int>& poses,
                       int bone, int j) {
  double e = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Affine34& m = motions[i][static_cast<std::size_t>(bone)];
    e +=
        (m.leftCols<3>() * a.rest.col(j) + m.col(3) - a.poses[static_cast<std::size_t>(poses[i])].col(j)).squaredNorm();
  }
  return e;
}

// Each label keeps its largest connected component; other pieces join the adjacent label
// they share most edges with (pieces with no other label around stay).
void enforceConnectivity(std::vector<int>& label, const std::vector<std::vector<int>>& nb, int count) {
  const int n = static_cast<int>(label.size());
  for (int pass = 0; pass < 4; ++pass) {
    std::vector<int> comp(static_cast<std::size_t>(n), -1);
    std::vector<int> compLabel, compSize;
    for (int s = 0; s < n; ++s) {
      if (comp[static_cast<std::size_t>(s)] >= 0) continue;
      const int c = static_cast<int>(compSize.size());
      compLabel.push_back(label[static_cast<std::size_t>(s)]);
      compSize.push_back(0);
      std::vector<int> stack{s};
      comp[static_cast<std::size_t>(s)] = c;
      while (!stack.empty()) {
        const int v = stack.back();
        stack.pop_back();
        ++compSize[static_cast<std::size_t>(c)];
        for (int u : nb[static_cast<std::size_t>(v)])
          if (comp[static_cast<std::size_t>(u)] < 0 &&
              label[static_cast<std::size_t>(u)] == label[static_cast<std::size_t>(s)]) {
            comp[static_cast<std::size_t>(u)] = c;
            stack.push_back(u);
          }
      }
    }
    std::vector<int> largest(static_cast<std::size_t>(count), -1);
    for (std::size_t c = 0; c < compSize.size(); ++c) {
      int& l = largest[static_cast<std::size_t>(compLabel[c])];
      if (l < 0 || compSize[c] > compSize[static_cast<std::size_t>(l)]) l = static_cast<int>(c);
    }
    std::vector<std::map<int, int>> contact(compSize.size());
    for (int v = 0; v < n; ++v)
      for (int u : nb[static_cast<std::size_t>(v)])
        if (label[static_cast<std::size_t>(u)] != label[static_cast<std::size_t>(v)])
          ++contact[static_cast<std::size_t>(comp[static_cast<std::size_t>(v)])][label[static_cast<std::size_t>(u)]];
    bool changed = false;
    std::vector<int> target(compSize.size(), -1);
    for (std::size_t c = 0; c < compSize.size(); ++c) {
      if (largest[static_cast<std::size_t>(compLabel[c])] == static_cast<int>(c) || contact[c].empty()) continue;
      target[c] = std::max_element(contact[c].begin(), contact[c].end(), [](const auto& x, const auto& y) {
                    return x.second < y.second;
                  })->first;
    }
    for (int v = 0; v < n; ++v) {
      const int t = target[static_cast<std::size_t>(comp[static_cast<std::size_t>(v)])];
      if (t >= 0) {
        label[static_cast<std::size_t>(v)] = t;
        changed = true;
      }
    }
    if (!changed) break;
  }
}

}  // namespace

std::vector<int> clusterByTrajectories(const MeshAnimation& a, const ClusterOptions& opt) {
  validateAnimation(a, "bone clustering");
  const int n = a.vertexCount();
  if (opt.bones < 1 || opt.bones > n)
    throw InputError("bone clustering", "bone count " + std::to_string(opt.bones) + " must be in [1, " +
                                            std::to_string(n) + "] (the vertex count)");
  const std::vector<int> poses = samplePoseIndices(a.poseCount(), opt.samplePoses);
  // Trajectory feature: rest position and the sampled poses' positions, stacked.
  const int dim = 3 * static_cast<int>(poses.size() + 1);
  Eigen::MatrixXd feat(dim, n);
  for (int j = 0; j < n; ++j) {
    feat.block<3, 1>(0, j) = a.rest.col(j);
    for (std::size_t i = 0; i < poses.size(); ++i)
      feat.block<3, 1>(3 * static_cast<Eigen::Index>(i + 1), j) = a.poses[static_cast<std::size_t>(poses[i])].col(j);
  }
  // Farthest-point seeds (deterministic: the first seed is the vertex farthest from the mean).
  const Eigen::VectorXd mean = feat.rowwise().mean();
  Eigen::Index first = 0;
  (feat.colwise() - mean).colwise().squaredNorm().maxCoeff(&first);
  std::vector<int> label(static_cast<std::size_t>(n), 0);
  Eigen::VectorXd dist = (feat.colwise() - feat.col(first)).colwise().squaredNorm().transpose();
  for (int b = 1; b < opt.bones; ++b) {
    Eigen::Index next = 0;
    dist.maxCoeff(&next);
    const Eigen::VectorXd d = (feat.colwise() - feat.col(next)).colwise().squaredNorm().transpose();
    for (int j = 0; j < n; ++j)
      if (d[j] < dist[j]) {
        dist[j] = d[j];
        label[static_cast<std::size_t>(j)] = b;
      }
  }
  const auto nb = vertexNeighbours(a.faces, n);
  enforceConnectivity(label, nb, opt.bones);
  for (int it = 0; it < opt.iterations; ++it) {
    const auto motions = labelMotions(a, label, opt.bones, poses, 1e-9);
    std::vector<int> next(label.size());
    std::vector<double> best(label.size(), std::numeric_limits<double>::infinity());
    std::vector<int> used(static_cast<std::size_t>(opt.bones), 0);
    for (int j = 0; j < n; ++j) {
      for (int b = 0; b < opt.bones; ++b) {
        const double e = trajectoryError(a, motions, poses, b, j);
        if (e < best[static_cast<std::size_t>(j)]) {
          best[static_cast<std::size_t>(j)] = e;
          next[static_cast<std::size_t>(j)] = b;
        }
      }
      ++used[static_cast<std::size_t>(next[static_cast<std::size_t>(j)])];
    }
    // An emptied cluster restarts at the worst-predicted vertex.
    for (int b = 0; b < opt.bones; ++b)
      if (used[static_cast<std::size_t>(b)] == 0) {
        const auto worst = std::max_element(best.begin(), best.end()) - best.begin();
        next[static_cast<std::size_t>(worst)] = b;
        best[static_cast<std::size_t>(worst)] = 0;
      }
    enforceConnectivity(next, nb, opt.bones);
    const bool same = next == label;
    label = std::move(next);
    if (opt.progress) opt.progress(same ? opt.iterations : it + 1, opt.iterations);
    if (same) break;
  }
  // Issue 18: connectivity enforcement can empty a cluster (a motionless or one-pose
  // animation has nothing to tell clusters apart): renumber the labels used to 0..S'-1, so
  // the segment ids have no gaps and weightsFromSegments accepts them (S' <= bones).
  // Ids keep their order; without a gap nothing changes.
  std::vector<int> renumber(static_cast<std::size_t>(opt.bones), -1);
  for (int l : label) renumber[static_cast<std::size_t>(l)] = 0;
  int used = 0;
  for (int& r : renumber)
    if (r == 0) r = used++;
  for (int& l : label) l = renumber[static_cast<std::size_t>(l)];
  return label;
}

SkinWeights weightsFromSegments(const MeshAnimation& a, const std::vector<int>& segment,
                                const SegmentWeightOptions& opt) {
  validateAnimation(a, "segment weights");
  const int n = a.vertexCount();
  if (static_cast<int>(segment.size()) != n)
    throw InputError("segment weights", "segment id vector has " + std::to_string(segment.size()) +
                                            " entries, the mesh " + std::to_string(n) + " vertices");
  const int count = segment.empty() ? 0 : *std::max_element(segment.begin(), segment.end()) + 1;
  std::vector<int> used(static_cast<std::size_t>(std::max(count, 0)), 0);
  for (int s : segment) {
    if (s < 0) throw InputError("segment weights", "negative segment id");
    ++used[static_cast<std::size_t>(s)];
  }
  for (int s = 0; s < count; ++s)
    if (!used[static_cast<std::size_t>(s)])
      throw InputError("segment weights",
                       "segment ids must be 0..S-1 with every id used; " + std::to_string(s) + " is missing");
  const std::vector<int> poses = samplePoseIndices(a.poseCount(), opt.samplePoses);
  const auto motions = labelMotions(a, segment, count, poses, opt.regularization);
  const auto nb = vertexNeighbours(a.faces, n);
  std::vector<std::set<int>> adj(static_cast<std::size_t>(count));
  for (int v = 0; v < n; ++v)
    for (int u : nb[static_cast<std::size_t>(v)])
      if (segment[static_cast<std::size_t>(u)] != segment[static_cast<std::size_t>(v)])
        adj[static_cast<std::size_t>(segment[static_cast<std::size_t>(v)])].insert(
            segment[static_cast<std::size_t>(u)]);

  SkinWeights w;
  w.resize(n, count);
  for (int j = 0; j < n; ++j) {
    const int own = segment[static_cast<std::size_t>(j)];
    std::vector<std::pair<double, int>> cand;
    for (int b : adj[static_cast<std::size_t>(own)]) cand.push_back({trajectoryError(a, motions, poses, b, j), b});
    std::sort(cand.begin(), cand.end());
    std::vector<int> bonesOf{own};
    for (std::size_t i = 0; i < cand.size() && bonesOf.size() < kMaxInfluences; ++i) bonesOf.push_back(cand[i].second);
    const int m = static_cast<int>(bonesOf.size());
    Eigen::MatrixXd g = Eigen::MatrixXd::Zero(m, m);
    Eigen::VectorXd h = Eigen::VectorXd::Zero(m);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      Eigen::Matrix3Xd cols(3, m);
      for (int c = 0; c < m; ++c) {
        const Affine34& mt = motions[i][static_cast<std::size_t>(bonesOf[static_cast<std::size_t>(c)])];
        cols.col(c) = mt.leftCols<3>() * a.rest.col(j) + mt.col(3);
      }
      g.noalias() += cols.transpose() * cols;
      h.noalias() += cols.transpose() * a.poses[static_cast<std::size_t>(poses[i])].col(j);
    }
    const Eigen::VectorXd x = solveConvexWeights(g, h);
    // Slots sorted by weight; zero-weight candidates stay as candidates for corrections.
    std::vector<int> order(static_cast<std::size_t>(m));
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int p, int q) { return x[p] > x[q]; });
    for (int s = 0; s < kMaxInfluences; ++s) {
      if (s < m) {
        w.bone(s, j) = bonesOf[static_cast<std::size_t>(order[static_cast<std::size_t>(s)])];
        w.weight(s, j) = x[order[static_cast<std::size_t>(s)]];
      } else {
        w.bone(s, j) = own;
        w.weight(s, j) = 0.0;
      }
    }
  }
  return w;
}

BonePose readTmat(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open the Tmat file");
  std::vector<Eigen::RowVector3d> rows;
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    std::istringstream ls(line);
    std::vector<double> v;
    double x;
    while (ls >> x) v.push_back(x);
    if (v.empty()) continue;
    if (v.size() != 3 || !ls.eof())
      throw InputError(path + ":" + std::to_string(lineNo), "expected 3 numbers per row of a 4x3 matrix");
    rows.emplace_back(v[0], v[1], v[2]);
  }
  if (rows.empty() || rows.size() % 4 != 0)
    throw InputError(path, std::to_string(rows.size()) + " rows: not a stack of 4x3 bone matrices");
  BonePose out(rows.size() / 4);
  for (std::size_t b = 0; b < out.size(); ++b) {
    Eigen::Matrix<double, 4, 3> t;
    for (int r = 0; r < 4; ++r) t.row(r) = rows[4 * b + static_cast<std::size_t>(r)];
    out[b] = t.transpose();  // [x 1] T  ==  T^T [x; 1]
    if (!out[b].allFinite()) throw InputError(path, "non-finite value in bone " + std::to_string(b));
  }
  return out;
}

Eigen::MatrixXd readDmat(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open the DMAT file");
  long long cols = -1, rows = -1;
  if (!(in >> cols >> rows) || cols <= 0 || rows <= 0 || cols * rows > 100000000LL)
    throw InputError(path, "bad DMAT header (expected 'cols rows')");
  Eigen::MatrixXd m(rows, cols);
  for (long long c = 0; c < cols; ++c)
    for (long long r = 0; r < rows; ++r)
      if (!(in >> m(r, c)))
        throw InputError(
            path, "DMAT ends after " + std::to_string(c * rows + r) + " of " + std::to_string(cols * rows) + " values");
  if (!m.allFinite()) throw InputError(path, "non-finite value");
  return m;
}

GroundTruthSkin loadGroundTruthSkin(const std::string& dir) {
  GroundTruthSkin gt;
  gt.anim = loadObjSequence(dir);
  const auto frames = listObjFrames(fs::path(dir).lexically_normal().string());
  const int n = gt.anim.vertexCount();
  std::vector<Eigen::MatrixXd> dmats;
  for (const auto& f : frames) {
    const fs::path p(f);
    gt.transforms.push_back(readTmat(fs::path(p).replace_extension(".Tmat").string()));
    dmats.push_back(readDmat(fs::path(p).replace_extension(".DMAT").string()));
    if (gt.transforms.back().size() != gt.transforms.front().size())
      throw InputError(f, "bone count differs between poses");
    if (dmats.back().rows() != n || dmats.back().cols() != 12)
      throw InputError(fs::path(p).replace_extension(".DMAT").string(),
                       "expected " + std::to_string(n) + " x 12 (per-vertex 4x3 transform)");
  }
  const int nb = static_cast<int>(gt.transforms.front().size());
  if (nb > 8) throw InputError(dir, "ground-truth recovery supports up to 8 bones, found " + std::to_string(nb));
  // Columns a_b = stack_t vec(T_b^t) (12 per pose, the DMAT row layout); G is shared by all vertices.
  const auto k = static_cast<Eigen::Index>(frames.size());
  Eigen::MatrixXd a(12 * k, nb);
  for (Eigen::Index t = 0; t < k; ++t)
    for (int b = 0; b < nb; ++b) {
      const Eigen::Matrix<double, 4, 3> tm =
          gt.transforms[static_cast<std::size_t>(t)][static_cast<std::size_t>(b)].transpose();
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 3; ++c) a(12 * t + 3 * r + c, b) = tm(r, c);
    }
  const Eigen::MatrixXd g = a.transpose() * a;
  Eigen::MatrixXd dense(nb, n);
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd d(12 * k);
    for (Eigen::Index t = 0; t < k; ++t) d.segment(12 * t, 12) = dmats[static_cast<std::size_t>(t)].row(j).transpose();
    const Eigen::VectorXd x = solveConvexWeights(g, a.transpose() * d);
    dense.col(j) = x;
    gt.dmatResidual = std::max(gt.dmatResidual, (a * x - d).cwiseAbs().maxCoeff());
  }
  gt.weights = SkinWeights::fromDense(dense);
  return gt;
}

}  // namespace strata::anim
