// Known-answer skinning data built directly with Eigen (no files): a tube along x split
// into a chain of bones with hierarchical joint rotations, skinned by LBS or DQS with
// known weights and transforms; and a highly deformable (non-skeletal) tube.
#pragma once

#include <vector>

#include "anim/fitting.h"
#include "anim/mesh_animation.h"
#include "anim/skinning.h"

namespace strata::anim {

struct SkinTestData {
  MeshAnimation anim;
  SkinWeights weights;               // the weights the poses were made with
  std::vector<BonePose> transforms;  // rest -> pose per pose (rigid)
  std::vector<int> segment;          // dominant bone of each vertex
};

struct ChainOptions {
  int bones = 4;
  int poses = 10;
  int ringsPerBone = 6;
  int ringVertices = 10;
  double radius = 0.25;
  double amplitude = 0.6;   // joint angle amplitude (radians)
  double blendWidth = 0.3;  // half width of the LBS/DQS blend zone around each joint
  SkinModel model = SkinModel::Lbs;
};

/// Tube of length `bones` along x; bone b spans x in [b, b+1] and rotates about joint
/// (b, 0, 0) relative to its parent, angles a smooth function of the pose index; the root
/// also translates. Vertices within blendWidth of a joint blend the two bones.
SkinTestData makeRigidChain(const ChainOptions& options);

/// The same tube deformed non-rigidly: twist growing along x, travelling radial bulges
/// and a bend whose curvature varies along x, all changing over time. Skinning with few
/// bones cannot reproduce it exactly (the "highly deformable" case of chapter 4).
MeshAnimation makeDeformableTube(int poses, int rings = 40, int ringVertices = 12);

/// A tube that winds up far from its rest shape: the twist about its axis grows along x
/// and over time to `turns` full turns at the tip in the last pose, while the tube bends
/// into an arc. The case where rest-pose fitting suffers most (blending bone transforms
/// that differ by large rotations) and pose-to-pose fitting only blends small steps.
MeshAnimation makeWindingTube(int poses, double turns = 1.0, int rings = 40, int ringVertices = 12);

}  // namespace strata::anim
