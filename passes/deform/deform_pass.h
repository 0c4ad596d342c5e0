// The deformation tool of thesis 8.2 as GPU compute passes feeding the graph: the linear
// space warp of the active strokes, iterative Laplacian smoothing of the influenced region
// (two passes per iteration: smooth into a scratch buffer, copy back) and the area/angle-
// weighted normals, each a separate pass, writing a mesh's vertex range of SceneGpu's vertex
// buffer in place (frame after frame: frame t deforms frame t - 1). The script, the
// geodesic falloff fields (Dijkstra on the CPU, once per stroke) and the CPU evaluation the
// passes are tested against are engine/anim/deform_tool.h; this library does not depend on
// strata_anim, so it takes the fields as plain arrays.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gpu/pipeline.h"
#include "gpu/resources.h"
#include "graph/graph.h"

namespace strata::gpu {
class GraphExecutor;
}

namespace strata::passes {

struct DeformStroke {
  float displacement[3] = {0, 0, 0};
  float radius = 0.0f;
  uint32_t firstFrame = 1, lastFrame = 1, smooth = 1;
  std::vector<float> weight, distance;  // per vertex (anim::StrokeField)
};

struct DeformInput {
  uint32_t vertexCount = 0;
  std::vector<uint32_t> indices;  // 3 per triangle
  std::vector<DeformStroke> strokes;
};

class DeformPass {
 public:
  /// Validates sizes (throws strata::Error) and uploads the fields and the mesh graph.
  /// `name` prefixes its passes and buffers in a graph (two meshes deformed in one graph).
  DeformPass(gpu::Context& ctx, const DeformInput& input, std::string name = "deform");

  struct Handles {
    graph::BufferHandle fields, adjacency, vertexFaces, triangles, strokes;
  };
  Handles importInto(graph::Graph& g) const;
  void bind(gpu::GraphExecutor& ex, const Handles& h) const;

  /// Adds warp, smoothing (as many iterations as the script's largest "smooth") and normal
  /// passes writing vertices [firstVertex, firstVertex + vertexCount) of `target`.
  void build(graph::Graph& g, const Handles& h, graph::BufferHandle target, uint32_t firstVertex);

  /// The strokes of frame t (host write between runs); frame 0 moves nothing. In place
  /// (default) each active stroke adds its per-frame step to the previous frame's result;
  /// `cumulative` (on top of a pass that rewrites the vertices every frame, e.g. GPU
  /// skinning) adds each started stroke's whole displacement so far, d * min(1, (t - first
  /// + 1) / frames), and smooths every frame from its first on.
  void setFrame(uint32_t t, bool cumulative = false);
  uint32_t vertexCount() const { return vertexCount_; }
  VkDeviceSize bytesHeld() const { return memory_.current(); }

 private:
  gpu::Context& ctx_;
  std::string name_;
  uint32_t vertexCount_, strokeCount_, maxSmooth_ = 0;
  std::vector<DeformStroke> strokes_;  // without the fields
  gpu::MemoryAccount memory_;
  gpu::Buffer fields_, adjacency_, vertexFaces_, triangles_, params_;
  gpu::DescriptorSetLayout setLayout_;
  gpu::PipelineLayout layout_;
  gpu::Pipeline warp_, smooth_, copy_, normals_;
};

}  // namespace strata::passes
