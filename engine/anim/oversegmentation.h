// Pose partitioning-aware over-segmentation (thesis 3.1.1, Def. 3.1-3.3, Alg. 3.1) and
// the ways of joining partitionings built on it (3.2.2-3.2.6).
#pragma once

#include <vector>

#include "anim/mesh_graph.h"

namespace strata::anim {

/// The over-segmentations of every prefix of the poses: levels[i][v] = segment(v, i), the
/// segment of v in OS(p_0 .. p_{i-1}) (Def. 3.3). levels[0] is the mesh's connected
/// components (the empty CAV), levels.back() the final over-segmentation OS(A).
/// Property 3.1 holds by construction: each level refines the one before.
struct OverSegmentation {
  std::vector<Partition> levels;
  const Partition& segments() const { return levels.back(); }
  int segmentCount() const { return labelCount(levels.back()); }
};

/// Alg. 3.1: the maximal connected sets of vertices with equal clustering animation
/// vector (Def. 3.1) over all pose partitions, by one pruned BFS over the edges.
Partition overSegment(const MeshGraph& g, const std::vector<Partition>& posePartitions);

/// The join of two partitionings: connected components of the edges on which both agree.
/// It is associative and commutative on partitions (up to relabelling), which is what
/// makes real-time, variable, combined and edited segmentation order-independent.
Partition join(const MeshGraph& g, const Partition& a, const Partition& b);

/// All prefix levels, by joining one pose at a time (O(|E|) per pose).
OverSegmentation overSegmentLevels(const MeshGraph& g, const std::vector<Partition>& posePartitions);

/// Real-time segmentation (3.2.2): each arriving pose partition is joined with the running
/// result; the history is kept so that the p2p-cleaning can run at any time. Editing or
/// adding a pose (3.2.6) is the same operation: its partition is joined with the current
/// final segmentation instead of recomputing from scratch.
class RealtimeSegmenter {
 public:
  explicit RealtimeSegmenter(const MeshGraph& g);
  void addPose(const Partition& posePartition);
  const Partition& current() const { return os_.segments(); }
  const OverSegmentation& overSegmentation() const { return os_; }
  const std::vector<Partition>& posePartitions() const { return poses_; }

 private:
  const MeshGraph* g_;
  std::vector<Partition> poses_;
  OverSegmentation os_;
};

/// Variable segmentation (3.2.3): result[t] = join(partition t, partition t+1); the last
/// pose keeps its own partition.
std::vector<Partition> variableSegmentation(const MeshGraph& g, const std::vector<Partition>& posePartitions);

/// Combining segmentations (3.2.5) of two features of one animation, or of two animations
/// related by a bijective vertex map: bToA[vB] = vA. Joined on graph `gA`. Throws
/// InputError unless the map is a bijection of the vertex sets.
Partition combineSegmentations(const MeshGraph& gA, const Partition& segA, const Partition& segB,
                               const std::vector<int>& bToA);

/// Editing (3.2.6): the partition of an edited or added pose joined with the final
/// segmentation of the original animation.
Partition editSegmentation(const MeshGraph& g, const Partition& finalSegmentation, const Partition& editedPose);

}  // namespace strata::anim
