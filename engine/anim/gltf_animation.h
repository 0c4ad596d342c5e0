// glTF 2.0 animations baked to poses (thesis 2.1: a mesh animation is a sequence of poses
// of fixed connectivity): node TRS animation, skins (linear blend skinning with the
// file's joints, weights and inverse bind matrices) and morph targets are evaluated at
// uniformly spaced times.
#pragma once

#include <string>

#include "anim/mesh_animation.h"

namespace strata::anim {

struct GltfBakeOptions {
  int animation = 0;  // index into the file's animations (ignored when it has none)
  int poses = 0;      // number of poses sampled over the animation's time range; 0: fps * duration + 1
  double fps = 24.0;  // used when poses == 0
  int maxPoses = 10000;
  bool weld = true;  // merge vertices split only by attributes (same rest position and same motion)
};

/// Loads a .gltf or .glb file and bakes its animation. All triangle primitives of the
/// default scene (or scene 0) become one mesh in world space. The rest pose is the scene
/// with no animation applied (default node transforms, the mesh's default morph weights).
/// Throws InputError for an unreadable or invalid file, accessors out of range, non-finite
/// data, a file without triangles, or an animation index out of range.
MeshAnimation loadGltfAnimation(const std::string& path, const GltfBakeOptions& options = {});

/// The one input rule of every strata-anim command: a folder of OBJ frames
/// (loadObjSequence) or a .gltf / .glb file (loadGltfAnimation, any case of the extension).
/// Anything else throws InputError naming the path and what is accepted.
MeshAnimation loadAnimation(const std::string& path, const GltfBakeOptions& options = {});

}  // namespace strata::anim
