#include "anim/procedural.h"

#include <cmath>
#include <numbers>
#include <string>

#include "core/error.h"

namespace strata::anim {

namespace {

void addQuad(std::vector<Eigen::Vector3i>& tris, int a, int b, int c, int d) {  // a b c d counter-clockwise
  tris.emplace_back(a, b, c);
  tris.emplace_back(a, c, d);
}

Eigen::Matrix3Xi toFaces(const std::vector<Eigen::Vector3i>& tris) {
  Eigen::Matrix3Xi f(3, static_cast<Eigen::Index>(tris.size()));
  for (std::size_t i = 0; i < tris.size(); ++i) f.col(static_cast<Eigen::Index>(i)) = tris[i];
  return f;
}

}  // namespace

ProceduralAnimation makeCylinderChain(int segments, const CylinderChainOptions& o) {
  if (segments < 1 || segments > 1000) throw InputError("makeCylinderChain", "segments must be in [1, 1000]");
  if (o.ringsPerSegment < 2 || o.sides < 3 || o.poses < 1 || !(o.radius > 0) || !(o.segmentLength > 0))
    throw InputError("makeCylinderChain", "needs ringsPerSegment >= 2, sides >= 3, poses >= 1, positive sizes");
  const int rings = segments * o.ringsPerSegment + 1;
  std::vector<Eigen::Vector3d> pts;
  std::vector<int> bone;
  for (int r = 0; r < rings; ++r) {
    const double x = o.segmentLength * r / o.ringsPerSegment;
    const int b = std::min(r / o.ringsPerSegment, segments - 1);
    for (int s = 0; s < o.sides; ++s) {
      const double phi = 2.0 * std::numbers::pi * s / o.sides;
      pts.emplace_back(x, o.radius * std::cos(phi), o.radius * std::sin(phi));
      bone.push_back(b);
    }
  }
  std::vector<Eigen::Vector3i> tris;
  for (int r = 0; r + 1 < rings; ++r)
    for (int s = 0; s < o.sides; ++s) {
      const int s1 = (s + 1) % o.sides;
      addQuad(tris, r * o.sides + s, r * o.sides + s1, (r + 1) * o.sides + s1, (r + 1) * o.sides + s);
    }
  if (o.caps) {
    const int c0 = static_cast<int>(pts.size());
    pts.emplace_back(0.0, 0.0, 0.0);
    bone.push_back(0);
    const int c1 = static_cast<int>(pts.size());
    pts.emplace_back(o.segmentLength * segments, 0.0, 0.0);
    bone.push_back(segments - 1);
    const int last = (rings - 1) * o.sides;
    for (int s = 0; s < o.sides; ++s) {
      const int s1 = (s + 1) % o.sides;
      tris.emplace_back(c0, s1, s);
      tris.emplace_back(c1, last + s, last + s1);
    }
  }

  ProceduralAnimation out;
  out.boneCount = segments;
  out.vertexBone = bone;
  out.anim.name = "cylinder-chain-" + std::to_string(segments);
  out.anim.rest.resize(3, static_cast<Eigen::Index>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i) out.anim.rest.col(static_cast<Eigen::Index>(i)) = pts[i];
  out.anim.faces = toFaces(tris);
  const double amp = o.maxAngleDeg * std::numbers::pi / 180.0;
  for (int p = 0; p < o.poses; ++p) {
    std::vector<Eigen::Isometry3d> T(static_cast<std::size_t>(segments));
    Eigen::Isometry3d parent = Eigen::Isometry3d::Identity();
    for (int b = 0; b < segments; ++b) {
      // Always bent the same way (0.3 .. 1 of the amplitude), so that the cumulative angles of
      // adjacent bones differ in every pose: each pose alone can separate all bones.
      const double wave = 0.5 + 0.5 * std::sin(2.0 * std::numbers::pi * (p + 1) / o.poses + 1.3 * b);
      const double angle = amp * (0.3 + 0.7 * wave);
      const Eigen::Vector3d joint(o.segmentLength * b, 0.0, 0.0);
      Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
      local.translate(joint);
      local.rotate(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()));
      local.translate(-joint);
      parent = parent * local;  // joint b in rest coordinates, moved by all bones before it
      T[static_cast<std::size_t>(b)] = parent;
    }
    Eigen::Matrix3Xd pose(3, out.anim.rest.cols());
    for (Eigen::Index v = 0; v < pose.cols(); ++v)
      pose.col(v) = T[static_cast<std::size_t>(bone[static_cast<std::size_t>(v)])] * out.anim.rest.col(v);
    out.anim.poses.push_back(std::move(pose));
    out.boneTransforms.push_back(std::move(T));
  }
  validateAnimation(out.anim, out.anim.name);
  return out;
}

ProceduralAnimation makeBendingBar(int lengthCells, int poses, double maxAngleDeg) {
  if (lengthCells < 1 || lengthCells > 100000 || poses < 1)
    throw InputError("makeBendingBar", "needs lengthCells in [1, 100000] and poses >= 1");
  // Cross-section: a 4-vertex square ring, tube along x, no caps (open ends).
  const double len = 4.0, half = 0.2;
  const int rings = lengthCells + 1;
  const double ys[4] = {-half, half, half, -half}, zs[4] = {-half, -half, half, half};
  std::vector<Eigen::Vector3i> tris;
  ProceduralAnimation out;
  out.anim.name = "bending-bar";
  out.anim.rest.resize(3, rings * 4);
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < 4; ++s) out.anim.rest.col(r * 4 + s) = Eigen::Vector3d(len * r / lengthCells, ys[s], zs[s]);
  for (int r = 0; r + 1 < rings; ++r)
    for (int s = 0; s < 4; ++s)
      addQuad(tris, r * 4 + s, r * 4 + (s + 1) % 4, (r + 1) * 4 + (s + 1) % 4, (r + 1) * 4 + s);
  out.anim.faces = toFaces(tris);
  for (int p = 0; p < poses; ++p) {
    const double total = maxAngleDeg * std::numbers::pi / 180.0 * (p + 1) / poses;
    Eigen::Matrix3Xd pose(3, out.anim.rest.cols());
    for (Eigen::Index v = 0; v < pose.cols(); ++v) {
      const Eigen::Vector3d q = out.anim.rest.col(v);
      // Bend about the z axis: centre line mapped to an arc of radius len / total.
      const double t = q.x() / len, a = total * t;
      const double R = len / total;
      pose.col(v) = Eigen::Vector3d((R - q.y()) * std::sin(a), R - (R - q.y()) * std::cos(a), q.z());
    }
    out.anim.poses.push_back(std::move(pose));
  }
  validateAnimation(out.anim, out.anim.name);
  return out;
}

ProceduralAnimation makeWavingFlag(int cellsX, int cellsY, int poses) {
  if (cellsX < 1 || cellsY < 1 || cellsX > 4096 || cellsY > 4096 || poses < 1)
    throw InputError("makeWavingFlag", "needs cells in [1, 4096] and poses >= 1");
  const double w = 3.0, hgt = 2.0;
  const int nx = cellsX + 1, ny = cellsY + 1;
  ProceduralAnimation out;
  out.anim.name = "waving-flag";
  out.anim.rest.resize(3, nx * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) out.anim.rest.col(j * nx + i) = Eigen::Vector3d(w * i / cellsX, hgt * j / cellsY, 0.0);
  std::vector<Eigen::Vector3i> tris;
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) addQuad(tris, j * nx + i, j * nx + i + 1, (j + 1) * nx + i + 1, (j + 1) * nx + i);
  out.anim.faces = toFaces(tris);
  for (int p = 0; p < poses; ++p) {
    const double phase = 2.0 * std::numbers::pi * p / poses;
    Eigen::Matrix3Xd pose(3, out.anim.rest.cols());
    for (Eigen::Index v = 0; v < pose.cols(); ++v) {
      const Eigen::Vector3d q = out.anim.rest.col(v);
      const double s = q.x() / w;
      const double z = 0.35 * s * std::sin(2.5 * q.x() - phase + 0.6 * q.y());
      // Pull x in a little where the cloth bulges, as cloth would.
      pose.col(v) = Eigen::Vector3d(q.x() * (1.0 - 0.05 * s * std::abs(std::sin(phase))), q.y() - 0.1 * s * s, z);
    }
    out.anim.poses.push_back(std::move(pose));
  }
  validateAnimation(out.anim, out.anim.name);
  return out;
}

}  // namespace strata::anim
