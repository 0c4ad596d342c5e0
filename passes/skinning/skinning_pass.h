// GPU skinning (thesis 2.3): a compute pass that skins a rest pose with per-frame bone
// matrices (LBS, eq. 2.3) or dual quaternions (DQS, eq. 2.5) into a vertex buffer in
// SceneGpu's layout (position + normal, 24 bytes per vertex), so the geometry passes draw
// the skinned mesh. The target is an imported buffer of the graph (normally SceneGpu's own
// vertex buffer, SceneGpu::Handles::vertices), so the pass is a culling root; it writes it
// as StorageWriteCompute and the geometry passes read it as VertexBuffer, so the graph
// derives the barrier. Inputs are the packed float arrays of engine/anim (SKINNING.md, "GPU
// layout"); this library does not depend on strata_anim.
#pragma once

#include <cstdint>
#include <vector>

#include "gpu/pipeline.h"
#include "gpu/resources.h"
#include "graph/graph.h"

namespace strata::gpu {
class GraphExecutor;
}

namespace strata::passes {

enum class SkinningModel : uint32_t { Lbs = 0, Dqs = 1 };

struct SkinningInput {
  SkinningModel model = SkinningModel::Lbs;
  std::vector<float> restPositions;  // 3 per vertex
  std::vector<float> restNormals;    // 3 per vertex (unit)
  std::vector<uint32_t> bones;       // 4 per vertex (anim::packInfluences: slot 0 dominant)
  std::vector<float> weights;        // 4 per vertex, convex
  uint32_t boneCount = 0;
  /// Per frame, per bone: 12 floats (LBS: rows of [N | t], anim::packBoneMatrices) or 8
  /// (DQS: real xyzw, dual xyzw, anim::packDualQuats). Frames back to back.
  std::vector<float> frames;
  /// Pose-to-pose playback (eq. 4.9-4.11): frame t's bones map pose t-1 to pose t, and
  /// every frame after the first skins the target's previous contents in place.
  bool sequential = false;
};

class SkinningPass {
 public:
  /// Validates sizes and bone indices (throws strata::Error) and uploads the inputs.
  SkinningPass(gpu::Context& ctx, const SkinningInput& input);

  struct Handles {
    graph::BufferHandle rest, influences, bones, params;
  };
  /// Imports the input buffers into `g` (once per graph).
  Handles importInto(graph::Graph& g) const;
  void bind(gpu::GraphExecutor& ex, const Handles& h) const;

  /// Adds the compute pass "name": writes vertexCount() vertices starting at vertex
  /// `firstVertex` of `target` (an imported buffer of 24-byte vertices, storage usage).
  void build(graph::Graph& g, const Handles& h, graph::BufferHandle target, uint32_t firstVertex,
             const char* name = "skin");

  /// Chooses the frame the next run of the graph skins (host write, no re-recording). For a
  /// sequential input, `fromRest` = true restarts from the rest pose (frame 0), false skins
  /// the target's current contents.
  void setFrame(uint32_t frame, bool fromRest = true);

  uint32_t vertexCount() const { return vertexCount_; }
  uint32_t boneCount() const { return boneCount_; }
  uint32_t frameCount() const { return frameCount_; }
  SkinningModel model() const { return model_; }
  bool sequential() const { return sequential_; }
  VkDeviceSize bytesHeld() const { return memory_.current(); }

  static constexpr uint32_t kWorkgroupSize = 64;

 private:
  gpu::Context& ctx_;
  SkinningModel model_;
  bool sequential_;
  uint32_t vertexCount_ = 0, boneCount_ = 0, frameCount_ = 0;
  gpu::MemoryAccount memory_;
  gpu::Buffer rest_, influences_, bones_, params_;
  gpu::DescriptorSetLayout setLayout_;
  gpu::PipelineLayout layout_;
  gpu::Pipeline pipeline_;
};

}  // namespace strata::passes
