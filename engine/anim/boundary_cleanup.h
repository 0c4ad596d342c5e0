// Segment boundary clean-up (issue 16, "segments that make good bones"): segments made
// connected on the mesh graph, borders moved to follow the mesh's motion rather than the
// noise of the per-pose clusterings, small pieces absorbed; and the border-length-per-area
// measure that says how ragged a segmentation is. Not in the thesis (which judges a
// segmentation by the skin it yields, Fig. 3.11 (f), 3.12 (h)); SEGMENTATION.md.
#pragma once

#include <Eigen/Core>

#include "anim/mesh_graph.h"

namespace strata::anim {

struct MeshAnimation;

/// Border length of a vertex partition, in the rest pose: the border curve crosses each face
/// whose vertices carry different labels through the midpoints of its cut edges (a face
/// with three labels: each cut edge's midpoint to the centroid). `area` = the mesh's rest
/// area (the sum of the segments' areas).
struct BorderMeasure {
  double length = 0;
  double area = 0;
  int segments = 0;
  /// Sum of the segments' perimeters over the sum of their areas (each border counts for
  /// both of its sides): 2 length / area, in 1 / (rest-pose length unit).
  double perArea() const { return area > 0 ? 2.0 * length / area : 0.0; }
};
BorderMeasure measureBorders(const Eigen::Matrix3Xi& faces, const Eigen::Matrix3Xd& rest, const Partition& p);

struct BoundaryCleanupOptions {
  /// Rounds of motion-driven boundary moves (0 = only connectivity and small pieces).
  int iterations = 5;
  /// Weight of one neighbour with another label against the mean motion error (Potts term).
  double smoothness = 1.0;
  /// Poses (evenly spaced) on which the segments' rigid motions are fitted and compared.
  int samplePoses = 16;
  /// Segments with fewer vertices are absorbed by their neighbour of longest shared border.
  int minVertices = 4;
};

struct BoundaryCleanupReport {
  BorderMeasure before, after;
  int moved = 0;               // boundary vertex moves kept
  int absorbedComponents = 0;  // disconnected pieces and small segments absorbed
  int iterations = 0;          // motion rounds run (a round that lengthened the border is undone)
};

/// Every label's vertex set made one connected component of g: each piece other than a
/// label's largest (by area), and each label of fewer than `minVertices` vertices, goes to
/// the neighbouring label with which it shares the most edges (a piece with no neighbour,
/// e.g. a separate mesh component, gets a label of its own). Returns the canonical result.
Partition makeSegmentsConnected(const MeshGraph& g, const Partition& p, int minVertices, int* absorbed = nullptr);

/// The clean-up: connectivity as above, then rounds of boundary moves. Per round each
/// segment's rigid motion (rest -> sampled poses, Kabsch) is fitted; each boundary vertex
/// takes the label (its own or a neighbour's) minimising e_v(l) / mean_e + smoothness *
/// (neighbours not labelled l), e_v(l) its trajectory's squared error under l's motion;
/// then connectivity is restored. A round that lengthens the border is undone and ends the
/// clean-up, so after.length <= before.length. Returns a canonical partition.
Partition cleanSegmentBoundaries(const MeshAnimation& anim, const MeshGraph& g, const Partition& p,
                                 const BoundaryCleanupOptions& options, BoundaryCleanupReport* report = nullptr);

}  // namespace strata::anim
