// Exact-storage methods (PreCalc, S-buffer, K+B-SB) allocate the node buffer from a count
// pass, as the thesis does (5.1.1): F, the total fragment count, must be known on the CPU
// before the measured graph's node pool can be created, so the count runs in a graph of its
// own, before the measured one. That graph is not hidden: SizingGraph is built and run by the
// method's prepare(), kept, and shown through Method::sizingGraph() (vkbench --dot writes it
// after the measured graph). Its passes: sizing.clear, sizing.count (the scene's count pass),
// sizing.readback (a copy of the counts into a host-visible buffer released to HostRead).
// The measured graph still runs its own count pass every frame; a store that finds more
// fragments than F counts them as overflow.
#pragma once

#include <cstdint>
#include <memory>

#include "common/scene_gpu.h"
#include "gpu/resources.h"
#include "graph/graph.h"

namespace strata::passes {

class FragmentCapture;

class SizingGraph {
 public:
  /// Builds the graph for `scene` (kept by reference: it must outlive run()).
  SizingGraph(gpu::Context& ctx, const SceneGpu& scene);
  ~SizingGraph();
  SizingGraph(const SizingGraph&) = delete;
  SizingGraph& operator=(const SizingGraph&) = delete;

  /// Runs the graph once and returns the sum over pixels of min(f(p), bound): F itself with
  /// no bound, K+B-SB's storage with k.
  uint64_t run(uint32_t bound = UINT32_MAX);
  const graph::Graph& graph() const { return graph_; }

 private:
  gpu::Context& ctx_;
  const SceneGpu& scene_;
  graph::Graph graph_;
  SceneGpu::Handles handles_;
  std::unique_ptr<FragmentCapture> counter_;
  std::unique_ptr<gpu::Buffer> host_;
  graph::BufferHandle hostHandle_;
};

/// One SizingGraph built and run: sum over pixels of min(f(p), bound).
uint64_t countFragments(gpu::Context& ctx, const SceneGpu& scene, uint32_t bound = UINT32_MAX);

}  // namespace strata::passes
