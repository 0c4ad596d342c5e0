// Procedural mesh animations with known answers, for tests of segmentation and skinning:
// an articulated chain of rigid cylinder segments (known bones and per-vertex bone ids),
// a smoothly bending bar and a waving flag (highly deformable, no rigid parts).
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "anim/mesh_animation.h"

namespace strata::anim {

struct ProceduralAnimation {
  MeshAnimation anim;
  /// Ground-truth segment per vertex (the bone that moves it rigidly); empty for the
  /// deformable generators.
  std::vector<int> vertexBone;
  int boneCount = 0;
  /// boneTransforms[pose][bone]: rest -> pose rigid transform of each bone, so that
  /// poses[p].col(v) == boneTransforms[p][vertexBone[v]] * rest.col(v) exactly.
  std::vector<std::vector<Eigen::Isometry3d>> boneTransforms;
};

struct CylinderChainOptions {
  int ringsPerSegment = 6;  // rings of vertices per segment (>= 2)
  int sides = 12;           // vertices per ring (>= 3)
  double radius = 0.15;
  double segmentLength = 1.0;
  int poses = 12;
  double maxAngleDeg = 30.0;  // amplitude of each joint's bend (keep segments * amplitude < 180)
  bool caps = true;           // close both ends with a fan around a centre vertex
};

/// A tube along +x made of `segments` rigid segments; joint b (b >= 1) sits at
/// x = b * segmentLength and bends bone b relative to bone b-1 about the z axis by
/// maxAngle * (0.3 + 0.7 (0.5 + 0.5 sin(2 pi (p+1) / poses + 1.3 b))) (the root bone also
/// rotates about x = 0), so adjacent bones' rotation angles differ in every pose. Every vertex
/// belongs to one bone and moves rigidly with it; only the faces between the last ring of
/// one segment and the first ring of the next stretch.
ProceduralAnimation makeCylinderChain(int segments, const CylinderChainOptions& options = {});

/// A box-section bar along +x bent into a circular arc whose total angle grows from 0 to
/// maxAngleDeg over the poses (a smooth, non-articulated deformation).
ProceduralAnimation makeBendingBar(int lengthCells = 24, int poses = 8, double maxAngleDeg = 120.0);

/// A rectangular flag (grid in the xy plane) pinned at x = 0, with a travelling wave in z
/// whose amplitude grows with x: highly deformable.
ProceduralAnimation makeWavingFlag(int cellsX = 24, int cellsY = 12, int poses = 16);

}  // namespace strata::anim
