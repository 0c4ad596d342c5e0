// A scene's geometry on the GPU, shared by every pass that draws it: one vertex buffer
// (position + normal, interleaved), one index buffer, the per-draw records and the frame
// uniforms of shaders/include/scene_draw.glsl. Imported into a graph, so the graph never
// owns or culls them.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/mat4x4.hpp>

#include "gpu/pipeline.h"
#include "gpu/resources.h"

namespace strata::gpu {
class GraphExecutor;
}
#include "graph/graph.h"
#include "scene/scene.h"

namespace strata::passes {

struct DrawRange {
  uint32_t firstIndex;
  uint32_t indexCount;
  int32_t vertexOffset;
  uint32_t primitiveBase;  // triangles of the draws before this one in the frame
};

class SceneGpu {
 public:
  /// Uploads the scene. `drawOrder` permutes the objects' submission order (empty: as in
  /// the scene); primitive ids follow the submission order.
  SceneGpu(gpu::Context& ctx, const Scene& scene, uint32_t width, uint32_t height,
           std::vector<uint32_t> drawOrder = {});

  /// Imports the buffers into `g` (once per graph) and returns their handles.
  struct Handles {
    graph::BufferHandle vertices, indices, draws, frame;
  };
  Handles importInto(graph::Graph& g) const;
  void bind(gpu::GraphExecutor& ex, const Handles& h) const;

  /// Declares the reads every geometry pass makes.
  void declareReads(graph::PassBuilder& b, const Handles& h) const;

  /// The set-0 layout of scene_draw.glsl: binding 0 frame UBO, binding 1 draw records.
  static std::vector<gpu::Binding> bindings(VkShaderStageFlags stages);
  /// Writes bindings 0 and 1 of a set that uses `bindings()`.
  void writeDescriptors(gpu::Context& ctx, VkDescriptorSet set) const;

  /// Binds vertex and index buffers and issues every draw (push constant: draw index).
  void recordDraws(VkCommandBuffer cmd, VkPipelineLayout layout) const;
  /// The same in pieces: bind once, then issue draw `d` (for per-draw conditional rendering).
  void bindGeometry(VkCommandBuffer cmd) const;
  void recordDraw(VkCommandBuffer cmd, VkPipelineLayout layout, uint32_t d) const;
  /// World-space bounds of draw `d` (its mesh's vertices as uploaded, transformed).
  const std::pair<glm::vec3, glm::vec3>& drawBounds(uint32_t d) const { return drawBounds_.at(d); }

  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }
  const glm::mat4& viewProj() const { return viewProj_; }
  const glm::vec4& background() const { return background_; }
  uint64_t triangleCount() const { return triangles_; }
  const std::vector<DrawRange>& draws() const { return draws_; }
  VkDeviceSize bytesHeld() const { return memory_.current(); }

  /// The interleaved vertex buffer (kVertexStride bytes per vertex, vertex and storage
  /// usage) behind Handles::vertices. A pass that writes it (GPU skinning) declares the
  /// write on Handles::vertices; the geometry passes' VertexBuffer reads then follow it.
  const gpu::Buffer& vertexBuffer() const { return vertices_; }
  /// First vertex and vertex count of scene mesh `mesh` in vertexBuffer().
  uint32_t meshFirstVertex(uint32_t mesh) const { return meshVertices_.at(mesh).first; }
  uint32_t meshVertexCount(uint32_t mesh) const { return meshVertices_.at(mesh).second; }
  /// Overwrites mesh `mesh`'s vertices (6 floats each: position, normal) from the host,
  /// between runs of a graph (a staging copy that has finished when this returns).
  void updateMeshVertices(uint32_t mesh, const std::vector<float>& positionNormal);

  /// Replaces the camera (frame uniforms and viewProj()) from the host: a staging upload
  /// finished when this returns; no graph that reads the uniforms may be in flight.
  void setCamera(const Camera& camera);
  /// Records a transfer that rewrites the frame uniforms for `camera` at this size, as the
  /// constructor computes them for the scene's camera: for a pass that declares a
  /// TransferDst write of Handles::frame (strata-view's camera, recorded every frame).
  /// viewProj() keeps the camera of the constructor or the last setCamera().
  void recordCameraUpdate(VkCommandBuffer cmd, const Camera& camera) const;

  static constexpr uint32_t kVertexStride = 24;  // vec3 position, vec3 normal

 private:
  gpu::MemoryAccount memory_;
  gpu::Buffer vertices_, indices_, drawRecords_, frame_;
  std::vector<DrawRange> draws_;
  std::vector<std::pair<glm::vec3, glm::vec3>> drawBounds_;
  std::vector<std::pair<uint32_t, uint32_t>> meshVertices_;  // first vertex, count
  glm::mat4 viewProj_{1.0f};
  glm::vec4 background_{0.0f};
  uint32_t width_, height_;
  uint64_t triangles_ = 0;
};

/// Sets viewport and scissor to the full extent.
void setViewport(VkCommandBuffer cmd, uint32_t width, uint32_t height);

/// Begins dynamic rendering into a colour target (cleared to `clearColor`) and a depth
/// target (cleared to 1, stored when `keepDepth`), and sets the full-extent viewport.
void beginColorDepthRendering(VkCommandBuffer cmd, VkImageView color, VkImageView depth, uint32_t width,
                              uint32_t height, const glm::vec4& clearColor, bool keepDepth = false);
/// The same with a raw clear value and the colour target's layout (e.g. an integer target in
/// GENERAL that a compute step reads between render passes).
void beginColorDepthRendering(VkCommandBuffer cmd, VkImageView color, VkImageLayout colorLayout, VkImageView depth,
                              uint32_t width, uint32_t height, const VkClearColorValue& clear, bool keepDepth);
/// Depth-only rendering (depth pass: cleared to 1; EQUAL pass: kept), full-extent viewport.
void beginDepthRendering(VkCommandBuffer cmd, VkImageView depth, uint32_t width, uint32_t height, bool clear);
/// Rendering with a read-only depth attachment (DEPTH_READ_ONLY_OPTIMAL, loaded, not
/// stored): a depth test against another pass's depth, full-extent viewport.
void beginDepthTestRendering(VkCommandBuffer cmd, VkImageView depth, uint32_t width, uint32_t height);
/// Rendering without attachments (passes that only write storage), full-extent viewport.
void beginNoAttachments(VkCommandBuffer cmd, uint32_t width, uint32_t height);

}  // namespace strata::passes
