// A mesh animation (thesis 2.1): a rest pose and a sequence of poses that share one
// connectivity (temporally coherent meshes). Positions are stored column-wise, 3 x V.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "scene/mesh.h"

namespace strata::anim {

struct MeshAnimation {
  std::string name;
  Eigen::Matrix3Xd rest;                // 3 x V rest (reference) pose
  std::vector<Eigen::Matrix3Xd> poses;  // P poses, each 3 x V
  Eigen::Matrix3Xi faces;               // 3 x F triangles, indices into the vertices

  int vertexCount() const { return static_cast<int>(rest.cols()); }
  int faceCount() const { return static_cast<int>(faces.cols()); }
  int poseCount() const { return static_cast<int>(poses.size()); }
};

/// One pose (3 x V positions) and the faces as an engine Mesh with smooth normals, ready for
/// SceneGpu.
Mesh toMesh(const Eigen::Matrix3Xd& positions, const Eigen::Matrix3Xi& faces, const std::string& name = "pose");

/// Throws InputError(source, ...) when the animation breaks the contract: no poses, a pose
/// whose vertex count differs from the rest pose, a non-finite coordinate, a face index out
/// of range, or a vertex far off the rest of the mesh (findOutlier).
void validateAnimation(const MeshAnimation& anim, const std::string& source);

/// A vertex of `positions` (3 x V) that lies absurdly far from the mesh: farther from the
/// per-axis median than kOutlierRatio times the median vertex distance to it (a typo, a
/// 1e30 written into one coordinate), or with a coordinate beyond kMaxCoordinate. Returns
/// the vertex index, or -1. Fitting such data would print absurd errors as results.
constexpr double kOutlierRatio = 1e4;
constexpr double kMaxCoordinate = 1e12;
int findOutlier(const Eigen::Matrix3Xd& positions);

/// Loads an OBJ sequence laid out as in shared/data/anim: a folder DIR of frames (sorted
/// by the number in their names: 1.obj < 2.obj < 10.obj; mesh_0001.obj ...) and a rest
/// pose DIR.obj beside it. Without DIR.obj the first frame is the rest pose. Every frame
/// must have the rest pose's vertex count and faces; anything else throws InputError
/// naming the frame.
MeshAnimation loadObjSequence(const std::string& dir);

/// The numbered frame files of an OBJ sequence folder in natural order ("*.obj", any case,
/// whose name contains a number; names that share a prefix are ordered by that number).
std::vector<std::string> listObjFrames(const std::string& dir);

/// The 1-based line of the `vertex`-th (0-based) "v" record of an OBJ file, or 0.
std::size_t objVertexLine(const std::string& path, int vertex);

}  // namespace strata::anim
