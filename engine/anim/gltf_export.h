// Writes a fitted skin as glTF 2.0: one mesh (the fit's rest pose, triangles, JOINTS_0 /
// WEIGHTS_0), one skin and one animation with a key per pose, so other tools can open it.
#pragma once

#include <string>

#include "anim/fitting.h"

namespace strata::anim {

struct GltfExportOptions {
  double framesPerSecond = 30.0;
};

struct GltfExportReport {
  int bones = 0;
  int poses = 0;
  bool projected = false;  // p2p: bone transforms are the rest-pose projection (see below)
  double exportErms = 0;   // E_RMS of what a glTF viewer shows (LBS of the exported bones)
  bool skeletal = true;    // rigid joints (rigid LBS, DQS); false: affine bones, rigid approximation exported
};

/// glTF skinning is standard LBS of per-joint skin matrices (global joint transform x
/// inverse bind matrix). The export is a skeleton: joint b is bound at the centroid c_b of
/// the rest-pose vertices it dominates (inverse bind matrix translate(-c_b)); the joints
/// form a tree derived from bone adjacency (a maximum spanning tree of the mesh edges
/// between the bones' vertices, rooted at the largest bone), and every key stores each
/// joint's *local* rigid transform (translation + rotation, scale 1, LINEAR), so the skin
/// matrix at key t is exactly the fitted rest -> pose bone M_b^t.
/// Rigid LBS and DQS fits are exported as they are (DQS bones blended linearly by
/// viewers). Affine LBS bones are not a skeleton: the joints animate a rigid
/// approximation (a rigid LBS fit with the same weights to the affine fit's own poses),
/// and the exact matrices ride along as an accessor named by the file's extras
/// ("strata.affineTransforms"; "strata.skeletal" = false). A PoseToPose fit has
/// per-vertex composed transforms (eq. 4.9) no glTF skin can hold: its reproduced poses are
/// projected onto rest-pose rigid bones, and the exact Q^t matrices are stored as an
/// accessor named "strata.p2pTransforms" (poses x bones x 12 floats, rows of [N | t]),
/// the anchors as "strata.p2pAnchors". JOINTS_0/WEIGHTS_0 follow the validator's rules
/// (zero-weight slots name joint 0, no duplicate joints, weights sum to 1 in float).
/// FILE.glb writes a binary container, any other name a .gltf with an embedded base64
/// buffer. Throws InputError when the file cannot be written or the fit is empty.
GltfExportReport exportGltf(const std::string& path, const SkinFit& fit, const Eigen::Matrix3Xi& faces,
                            const Eigen::Matrix3Xd& originalRest, const std::vector<Eigen::Matrix3Xd>& originalPoses,
                            const GltfExportOptions& options = {});

}  // namespace strata::anim
