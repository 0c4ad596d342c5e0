// The vertex graph of a mesh animation's fixed connectivity, and vertex partitions on it.
// Segmentation (thesis ch. 3) partitions vertices (S = V in Def. 2.2); every step below
// walks the edges E of this graph, so it is built once per animation.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace strata::anim {

struct MeshAnimation;

/// Undirected vertex adjacency in CSR form plus per-vertex areas.
struct MeshGraph {
  int vertexCount = 0;
  std::vector<int> offsets;                // V + 1
  std::vector<int> neighbours;             // 2|E|, sorted per vertex
  std::vector<std::pair<int, int>> edges;  // |E|, (u < v)
  Eigen::VectorXd vertexArea;              // 1/3 of the incident faces' rest-pose areas

  template <class F>
  void forNeighbours(int v, F&& f) const {
    for (int i = offsets[static_cast<std::size_t>(v)]; i < offsets[static_cast<std::size_t>(v) + 1]; ++i)
      f(neighbours[static_cast<std::size_t>(i)]);
  }
};

/// Builds the graph from the faces; vertex areas from `positions` (usually the rest pose).
/// Area a(S) of a vertex set S (eq. 3.1-3.4) is the sum of these, so that it is additive
/// when segments merge.
MeshGraph buildMeshGraph(const Eigen::Matrix3Xi& faces, const Eigen::Matrix3Xd& positions);
MeshGraph buildMeshGraph(const MeshAnimation& anim);

/// A vertex partition: label per vertex, labels 0..count-1.
using Partition = std::vector<int>;

/// Relabels in order of first occurrence (vertex 0 gets 0, ...) so that equal partitions
/// compare equal; returns the number of labels.
int canonicalize(Partition& p);
Partition canonical(Partition p);
int labelCount(const Partition& p);

/// Connected components of the subgraph whose edges join vertices with equal labels in
/// every partition of `parts` (the transitive closure of NS, Def. 3.2-3.3). O(|E| * parts).
Partition equalLabelComponents(const MeshGraph& g, const std::vector<const Partition*>& parts);

/// True when every label's vertex set is connected in g.
bool labelsConnected(const MeshGraph& g, const Partition& p);

/// Sum of vertex areas per label.
std::vector<double> labelAreas(const MeshGraph& g, const Partition& p, int count);

/// Sorted unique pairs (a < b) of labels that share a mesh edge.
std::vector<std::pair<int, int>> labelAdjacency(const MeshGraph& g, const Partition& p);

}  // namespace strata::anim
