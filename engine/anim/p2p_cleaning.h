// p2p-cleaning (thesis 3.1.2, Alg. 3.2, eq. 3.1-3.4): progressive decimation of the
// over-segmentation from the last pose to the first, with the resolution parameter h.
#pragma once

#include <cstdint>
#include <vector>

#include "anim/mesh_graph.h"
#include "anim/oversegmentation.h"

namespace strata::anim {

/// What the cleaning needs besides h, computed once for any number of h values: per pose
/// the area of each cluster C_p (eq. 3.1) and of each segment of the prefix
/// over-segmentation segment(., p-1) (eq. 3.2), and OS(A)'s segments with what the cleaning
/// reads of them (it only ever merges whole OS(A) segments).
struct CleaningContext {
  const MeshGraph* graph = nullptr;
  const OverSegmentation* os = nullptr;
  int poseCount = 0;
  std::vector<std::vector<double>> clusterArea;  // [pose][cluster label of that pose's partition]
  std::vector<std::vector<double>> levelArea;    // [pose][segment of levels[pose]]
  // OS(A) = os->segments(), canonical (labels in order of their first vertex).
  Partition base;
  int segments = 0;
  std::vector<int> firstVertex;                   // [segment]
  std::vector<double> segmentArea;                // [segment]: its vertices' areas summed in vertex order
  double totalArea = 0;                           // of all vertices
  std::vector<std::pair<int, int>> segmentPairs;  // labelAdjacency(graph, base)
  std::vector<std::pair<int, int>> runs;  // (first vertex, segment) of each run of consecutive vertices of one segment
  // [pose][segment]: the cluster label (cav[pose]) and the levels[pose] segment of the
  // segment's first vertex (uniform over the segment).
  std::vector<std::vector<int>> segmentCluster, segmentLevel;
};

/// `threads`: workers over the poses (0: all cores); the result does not depend on it.
CleaningContext prepareCleaning(const MeshGraph& g, const std::vector<Partition>& posePartitions,
                                const OverSegmentation& os, int threads = 1);

struct CleaningOptions {
  double h = 0.05;                // in [0, 1]
  std::uint64_t shuffleSeed = 0;  // != 0: visit segments and apply reductions in a random order (tests Lemma 3.1)
  int maxRounds = 1;  // reduction rounds per pose (1: each S_A examined once, as in Alg. 3.2); 0: until none applies
};

struct CleaningStats {
  int reductions = 0;  // segments absorbed, all poses
  int rounds = 0;      // reduction rounds, all poses
};

/// Runs R_p(h) for p = last .. first on the final over-segmentation and returns the
/// cleaned segmentation (canonical labels). Within a pose, areas are those at the start of
/// the pose (Alg. 3.2 leaves a(S_B) unchanged after an absorption) and each merged group
/// keeps the cav and area of its largest member. In a round, every eligible S_A (eq. 3.1,
/// 3.2) points to its largest neighbour S_B of equal cav[1, p-1], different cav[p] and
/// larger area (eq. 3.3, 3.4; ties to the smaller first vertex); the pointers form a forest
/// since areas grow along them, and all of a round's pointers are applied at once, so the
/// result does not depend on the order of the reductions (Lemma 3.1) by construction. By
/// default there is one round per pose: each S_A is examined once against the neighbourhood
/// at the start of the pose, as Alg. 3.2's loop examines each S_A once. maxRounds = 0 repeats
/// rounds until no S_A has an S_B (more merging, but the segment count then jumps around at
/// small h on real data: see SEGMENTATION.md).
Partition p2pClean(const CleaningContext& ctx, const CleaningOptions& options, CleaningStats* stats = nullptr);

/// Multi-resolution (3.2.4) is p2pClean for each h. Larger h removes larger parts; the
/// segment count falls with h (tested on doubling and fine grids), though the rule does not
/// guarantee it: a merge at a late pose under a larger h can make a segment too large to be
/// absorbed at an earlier pose.

}  // namespace strata::anim
