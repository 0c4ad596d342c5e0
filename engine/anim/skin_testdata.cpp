#include "anim/skin_testdata.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace strata::anim {
namespace {

struct Tube {
  Eigen::Matrix3Xd rest;
  Eigen::Matrix3Xi faces;
};

Tube makeTube(double length, int rings, int ringVertices, double radius) {
  Tube t;
  t.rest.resize(3, rings * ringVertices);
  for (int r = 0; r < rings; ++r)
    for (int k = 0; k < ringVertices; ++k) {
      const double a = 2.0 * M_PI * k / ringVertices;
      t.rest.col(r * ringVertices + k) =
          Eigen::Vector3d(length * r / (rings - 1), radius * std::cos(a), radius * std::sin(a));
    }
  t.faces.resize(3, 2 * (rings - 1) * ringVertices);
  int f = 0;
  for (int r = 0; r + 1 < rings; ++r)
    for (int k = 0; k < ringVertices; ++k) {
      const int a = r * ringVertices + k, b = r * ringVertices + (k + 1) % ringVertices;
      const int c = a + ringVertices, d = b + ringVertices;
      t.faces.col(f++) = Eigen::Vector3i(a, b, d);
      t.faces.col(f++) = Eigen::Vector3i(a, d, c);
    }
  return t;
}

Affine34 rigid(const Eigen::Matrix3d& r, const Eigen::Vector3d& t) {
  Affine34 m;
  m.leftCols<3>() = r;
  m.col(3) = t;
  return m;
}

}  // namespace

SkinTestData makeRigidChain(const ChainOptions& o) {
  SkinTestData d;
  const int rings = o.bones * o.ringsPerBone + 1;
  Tube tube = makeTube(static_cast<double>(o.bones), rings, o.ringVertices, o.radius);
  d.anim.name = "rigid-chain";
  d.anim.rest = tube.rest;
  d.anim.faces = tube.faces;
  const int n = static_cast<int>(tube.rest.cols());
  d.weights.resize(n, o.bones);
  d.segment.resize(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    const double x = tube.rest(0, j);
    const int b = std::clamp(static_cast<int>(std::floor(x)), 0, o.bones - 1);
    // Nearest interior joint and the blend across it (smoothstep of the signed distance).
    const int joint = std::clamp(static_cast<int>(std::lround(x)), 1, std::max(1, o.bones - 1));
    const double s = o.blendWidth > 0 ? (x - joint) / o.blendWidth : 2.0;
    if (o.bones > 1 && o.blendWidth > 0 && std::abs(s) < 1.0) {
      const double u = 0.5 * (s + 1.0), child = u * u * (3.0 - 2.0 * u);
      d.weights.bone(0, j) = child >= 0.5 ? joint : joint - 1;
      d.weights.bone(1, j) = child >= 0.5 ? joint - 1 : joint;
      d.weights.weight(0, j) = std::max(child, 1.0 - child);
      d.weights.weight(1, j) = std::min(child, 1.0 - child);
    } else {
      d.weights.bone(0, j) = b;
      d.weights.weight(0, j) = 1.0;
    }
    d.segment[static_cast<std::size_t>(j)] = d.weights.bone(0, j);
  }
  for (int t = 0; t < o.poses; ++t) {
    const double ph = 2.0 * M_PI * t / std::max(1, o.poses);
    BonePose bones(static_cast<std::size_t>(o.bones));
    // Root: a translation and a rotation about y; each child: rotation about its joint,
    // about an axis that changes from bone to bone (so every axis is exercised).
    Affine34 parent = rigid(Eigen::AngleAxisd(0.3 * std::sin(ph), Eigen::Vector3d::UnitY()).toRotationMatrix(),
                            Eigen::Vector3d(0.2 * std::sin(ph), 0.1 * t / std::max(1, o.poses), 0.1 * std::cos(ph)));
    bones[0] = parent;
    for (int b = 1; b < o.bones; ++b) {
      const Eigen::Vector3d axis = Eigen::Vector3d(0.2 * b, 1.0 - 0.3 * (b % 2), 0.5 + 0.5 * (b % 3)).normalized();
      const double angle = o.amplitude * std::sin(ph * (1.0 + 0.3 * b) + 0.7 * b);
      const Eigen::Matrix3d r = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
      const Eigen::Vector3d jnt(static_cast<double>(b), 0, 0);
      parent = compose(parent, rigid(r, jnt - r * jnt));  // rotate about the joint, then the parent
      bones[static_cast<std::size_t>(b)] = parent;
    }
    d.anim.poses.push_back(o.model == SkinModel::Lbs ? skinLbs(d.anim.rest, d.weights, bones)
                                                     : skinDqs(d.anim.rest, d.weights, toDualQuats(bones)));
    d.transforms.push_back(std::move(bones));
  }
  return d;
}

MeshAnimation makeDeformableTube(int poses, int rings, int ringVertices) {
  Tube tube = makeTube(4.0, rings, ringVertices, 0.3);
  MeshAnimation a;
  a.name = "deformable-tube";
  a.rest = tube.rest;
  a.faces = tube.faces;
  for (int t = 0; t < poses; ++t) {
    const double ph = 2.0 * M_PI * t / std::max(1, poses);
    Eigen::Matrix3Xd p(3, a.rest.cols());
    for (Eigen::Index j = 0; j < a.rest.cols(); ++j) {
      const Eigen::Vector3d v = a.rest.col(j);
      const double x = v.x();
      const double twist = 0.8 * std::sin(ph) * x;                     // twist grows along x
      const double bulge = 1.0 + 0.35 * std::sin(3.0 * x - 2.0 * ph);  // travelling bulge
      const double c = std::cos(twist), s = std::sin(twist);
      Eigen::Vector3d q(x, bulge * (c * v.y() - s * v.z()), bulge * (s * v.y() + c * v.z()));
      const double bend = 0.35 * std::sin(ph + 0.5 * x) * x;  // curvature varies along x
      q.y() += bend * x * 0.3;
      q.z() += 0.2 * std::sin(2.0 * ph) * x * x * 0.2;
      q.x() *= 1.0 + 0.1 * std::sin(ph);  // stretch
      p.col(j) = q;
    }
    a.poses.push_back(std::move(p));
  }
  return a;
}

MeshAnimation makeWindingTube(int poses, double turns, int rings, int ringVertices) {
  const double length = 4.0;
  Tube tube = makeTube(length, rings, ringVertices, 0.3);
  MeshAnimation a;
  a.name = "winding-tube";
  a.rest = tube.rest;
  a.faces = tube.faces;
  for (int t = 0; t < poses; ++t) {
    const double u = poses > 1 ? static_cast<double>(t + 1) / poses : 1.0;
    const double kappa = 0.6 * u;  // arc curvature grows over time
    Eigen::Matrix3Xd p(3, a.rest.cols());
    for (Eigen::Index j = 0; j < a.rest.cols(); ++j) {
      const Eigen::Vector3d v = a.rest.col(j);
      const double x = v.x();
      const double twist = 2.0 * M_PI * turns * u * (x / length);
      const double c = std::cos(twist), s = std::sin(twist);
      const double y = c * v.y() - s * v.z(), z = s * v.y() + c * v.z();
      // Bend in the x-y plane: the axis point at arc length x, the cross-section's y
      // along the arc normal.
      const double ang = kappa * x;
      const double r = 1.0 / kappa;
      const Eigen::Vector3d axis(r * std::sin(ang), r * (1.0 - std::cos(ang)), 0.0);
      const Eigen::Vector3d normal(-std::sin(ang), std::cos(ang), 0.0);
      p.col(j) = axis + y * normal + Eigen::Vector3d(0, 0, z);
    }
    a.poses.push_back(std::move(p));
  }
  return a;
}

}  // namespace strata::anim
