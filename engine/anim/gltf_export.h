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

/// glTF skinning is standard LBS of per-joint rest -> pose matrices. Each bone b becomes
/// two nodes: a parent with translation t, rotation U and scale Sigma, and a child joint
/// with rotation V^T, where [N | t] = [U Sigma V^T | t] (SVD; det(U) = det(V) = +1, a
/// reflection goes into the last scale): so affine LBS bones are exact at the keys
/// (STEP interpolation; a rigid DQS fit has Sigma = 1 and uses LINEAR interpolation). The
/// inverse bind matrices are identities (the fit's transforms start at the rest pose).
/// A PoseToPose fit has per-vertex composed transforms (eq. 4.9) no glTF skin can hold: its
/// reproduced poses are projected onto rest-pose bone transforms (a rest-pose fit of the
/// same model), and the exact Q^t matrices ride along as an accessor named in the
/// file's extras ("strata.p2pTransforms": poses x bones x 12 floats, rows of [N | t]).
/// DQS fits are exported with their rigid bones; glTF viewers blend them linearly.
/// FILE.glb writes a binary container, any other name a .gltf with an embedded base64
/// buffer. Throws InputError when the file cannot be written or the fit is empty.
GltfExportReport exportGltf(const std::string& path, const SkinFit& fit, const Eigen::Matrix3Xi& faces,
                            const Eigen::Matrix3Xd& originalRest, const std::vector<Eigen::Matrix3Xd>& originalPoses,
                            const GltfExportOptions& options = {});

}  // namespace strata::anim
