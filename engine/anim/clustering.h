// Per-pose partitioning (thesis 3.3) and the global baselines: every method here turns a
// per-vertex scalar feature into a vertex partition. The per-pose methods return
// connected clusters (each label's vertices are connected in the mesh graph).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "anim/features.h"
#include "anim/mesh_graph.h"

namespace strata::anim {

enum class PartitionMethod {
  Hierarchical,   // top-down: repeatedly split the cluster of largest feature SSE in two (3.3)
  RegionGrowing,  // multi-source seeded region growing (the fast path, [69])
};

PartitionMethod parsePartitionMethod(const std::string& name);  // hierarchical | growing
const char* partitionMethodName(PartitionMethod m);

/// Seeded region growing: every vertex of `mask` (all when empty) goes to the region that
/// reaches it first in order of |feature(v) - regionValue[r]|, growing only along edges;
/// so each region is connected and contains its seed. Vertices of the mask that no seed
/// can reach get -1. Labels are seed indices.
Partition seededRegionGrowing(const MeshGraph& g, const Eigen::VectorXd& feature, const std::vector<int>& seeds,
                              const std::vector<double>& regionValue, const std::vector<char>& mask = {});

/// Top-down hierarchical clustering into at most `clusters` connected clusters (fewer when
/// the feature is constant, at least one per connected component of the mesh). Each split
/// takes the cluster with the largest sum of squared deviations, finds the optimal 1D
/// two-means threshold of its values and grows the two halves from the vertices nearest
/// to their means, which keeps both halves connected.
Partition hierarchicalClustering(const MeshGraph& g, const Eigen::VectorXd& feature, int clusters);

/// Multi-source region growing from `clusters` seeds placed at the feature's quantiles,
/// re-seeded at the vertex nearest each region's mean for `iterations` rounds. One extra
/// seed per mesh component that received none.
Partition regionGrowing(const MeshGraph& g, const Eigen::VectorXd& feature, int clusters, int iterations = 5);

/// Plain 1D k-means (Lloyd, quantile seeding), ignoring connectivity: a global baseline
/// whose clusters may be disconnected.
Partition kMeans1D(const Eigen::VectorXd& feature, int clusters, int iterations = 5);

struct PosePartitionOptions {
  PartitionMethod method = PartitionMethod::Hierarchical;
  int clusters = 10;
  int iterations = 5;                                 // region growing only
  int threads = 0;                                    // 0: all cores
  std::function<void(int done, int total)> progress;  // called from worker threads, serialised
};

/// Partitions every pose's feature independently, in parallel over poses.
std::vector<Partition> partitionPoses(const MeshGraph& g, const FeatureSequence& features,
                                      const PosePartitionOptions& options);

}  // namespace strata::anim
