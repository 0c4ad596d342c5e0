// Proxy bones and vertex weights (thesis 2.3 item 3, 3.3.2 / [68]): bones at the segments
// of a segmentation, weights from a vertex's segment and its neighbouring segments; or
// given (the ground-truth skins of shared/data/anim/cylinder and cube).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "anim/fitting.h"
#include "anim/mesh_animation.h"
#include "anim/skinning.h"

namespace strata::anim {

struct ClusterOptions {
  int bones = 10;
  int iterations = 8;    // rigid re-assignment rounds
  int samplePoses = 24;  // poses used for the trajectories (evenly spaced; all when fewer)
  std::function<void(int done, int total)> progress;  // after each round (issue 18: --bones near V is slow)
};

/// A stand-in for the segmentation module (which the skinning only consumes as a
/// per-vertex segment id vector): farthest-point seeds on the vertex trajectories, then
/// rounds of "fit one rigid motion per cluster (Kabsch, rest -> each sampled pose), move
/// every vertex to the cluster whose motion predicts its trajectory best", then
/// connectivity: each cluster keeps its largest connected component, the other pieces
/// join the adjacent cluster they share most edges with. Returns ids in [0, bones).
/// Throws InputError when bones < 1 or bones > vertex count.
std::vector<int> clusterByTrajectories(const MeshAnimation& anim, const ClusterOptions& options);

struct SegmentWeightOptions {
  int samplePoses = 24;
  double regularization = 1e-9;
};

/// Bones at segments: segment s becomes bone s (ids must be 0..S-1, every id used). Each
/// vertex gets as candidates its own segment and the segments adjacent to it (mesh edges
/// between segments); the up to 4 candidates whose rigid motions (one per segment, fitted
/// over the sampled poses) predict the vertex's trajectory best are kept (its own always),
/// and their convex weights are the constrained least squares of solveConvexWeights.
/// Throws InputError on a wrong-sized or non-contiguous id vector.
SkinWeights weightsFromSegments(const MeshAnimation& anim, const std::vector<int>& segment,
                                const SegmentWeightOptions& options = {});

/// Ground truth of the CraGL inverse-skinning data (shared/data/anim/cylinder, cube).
/// Formats, as read from the files: NAME-N.Tmat is B stacked 4x3 matrices (text, 3
/// numbers a row) in the row-vector convention [x y z 1] * T, i.e. our M = T^T (3x4);
/// NAME-N.DMAT is libigl's DMAT ("cols rows", then column-major values) of a V x 12
/// matrix: per vertex the blended 4x3 transform sum_b w_bj T_b of pose N, row-major.
/// The weights are not stored: they are recovered per vertex as the convex least squares
/// fit of the DMAT rows by the bones' Tmat over all poses (exact for LBS data).
struct GroundTruthSkin {
  MeshAnimation anim;
  SkinWeights weights;
  std::vector<BonePose> transforms;  // per pose, rest -> pose (M^t)
  double dmatResidual = 0;           // max |DMAT - sum w T| after recovery
};
GroundTruthSkin loadGroundTruthSkin(const std::string& dir);

/// Reads one Tmat file (throws InputError naming the file and line on malformed input).
BonePose readTmat(const std::string& path);
/// Reads a libigl DMAT file as a rows x cols matrix.
Eigen::MatrixXd readDmat(const std::string& path);

/// Vertex adjacency (unique neighbours) from the triangles.
std::vector<std::vector<int>> vertexNeighbours(const Eigen::Matrix3Xi& faces, int vertexCount);

}  // namespace strata::anim
