// Depth peeling and its coplanarity-aware (z-fighting) variants (thesis 2.4.2 and chapter 6):
// F2B, DUAL, BUN; F2B-2P, F2B-3P, DUAL-2P (Alg. 6.3); F2B-LL, DUAL-LL (Alg. 6.4); BUN-LL
// (6.2.4); F2B-FP, DUAL-FP, F2B-KB (Alg. 6.5); and the trim variants (8.1.2). What each
// variant draws is its row of peel_table.cpp; this class runs a row.
//
// The loop is unrolled into graph passes up to the bound `maxPasses` on geometry passes
// (peel_loop.cpp): every geometry pass, per-pixel step, culling query and combine of every
// iteration is its own pass with its declared accesses, so the graph places every barrier
// and times every pass. Iteration i's passes are conditional (graph::PassPredicate) on the
// count of pixels the previous iteration left to peel, so the loop ends on the GPU without a
// CPU round trip; the pixels left unpeeled at the bound are counted and reported.
// With `culling` (6.4) the Z-buffer variants skip, for the remaining passes, every object
// whose bounding box lies entirely in front of the pixels' last peeled depth (an occlusion
// query on the box per iteration, copied to a predicate word per object; results reused:
// an object culled once stays culled).
//
// The peeled layers are kept in one linked list per pixel (the pool of `poolPerPixel`
// fragments per pixel), so the effects and the accuracy check read them like an A-buffer.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/fragment_capture.h"
#include "gpu/queries.h"
#include "peel/peel_table.h"

namespace strata::passes {

class PeelMethod final : public FragmentCapture {
 public:
  PeelMethod(gpu::Context& ctx, const MethodParams& p, PeelVariant v);
  void capture(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) override;
  uint64_t bytesNeeded(uint64_t fragments, uint32_t w, uint32_t h) const override;
  VkDeviceSize ownBytes() const override { return own_.current(); }
  /// Composite mode: capture, then the frame from the pass-by-pass composite.
  graph::ImageHandle build(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) override;
  /// Trim variants: the trim of `setup` (mode Trim: its rule and clip plane; the image
  /// without setup.ghost); false for the other variants and for CSG / collide.
  bool buildTrim(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h, const TrimSetup& setup,
                 TrimOutputs& out) override;
  bool keepsFragments() const override { return !composite_ && !trim_; }
  uint32_t geometryPassesRun(const CaptureStats& s) const override;
  /// Pixels still peeling when the bound on passes stopped the loop (storage variants: with
  /// fragments left; Z-buffer variants: that peeled in the last iteration, so may have more).
  uint32_t pixelsLeftAtBound(const CaptureStats& s) const { return s.pixelsLeftAtBound; }
  /// Loop iterations the last run executed (of the maxIterations unrolled; 0 without a loop).
  uint32_t iterationsRun(const CaptureStats& s) const;
  /// Object-iterations the culling skipped in the last run (0 without culling).
  static uint32_t culledObjectIterations(const CaptureStats& s) { return s.culledDraws; }
  /// Trim variants: the per-pixel pick buffer (uvec2 per pixel, engine/scene/trim.h) that
  /// build() writes beside the image; invalid for the other variants.
  bool isTrim() const { return trim_; }
  graph::BufferHandle trimPicks;
  /// Dynamic-rule trim variants (trimdyn_f2b; variants/trimdyn.cpp, passes/trim/dyn_trim.h):
  /// the capture of S_t + S_r peeled with the dynamic rule of `params` (the host-written
  /// packDynTrimParams words) and `state` (DynTrimState's buffer of `stateBytes`: frame
  /// classes and kept bit vectors, read at the frame's start, rewritten on frames that start
  /// a sequence): the image and the pick buffer, as FragmentCapture::resolveDynTrim gives.
  bool isDynTrim() const { return layout_.dynTrim; }
  ResolveOutputs buildDynTrim(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h,
                              const gpu::Buffer& params, graph::BufferHandle state, uint64_t stateBytes);

 private:
  static constexpr uint32_t kPredicateBase = 4;  // peel_state.glsl: sharedCounters[4 + i] = iteration i's predicate
  static constexpr uint32_t kNone = 0xffffffffu;
  static constexpr uint64_t kDynInputBytes =
      32 * 4;  // trimdyn_peel_state.glsl: the state's copy at word kDynInputState
  // The descriptor sets every pass of the loop binds, allocated and written by the loop's
  // first pass (the reset) in every recording, so a loop of any length needs four sets (F2B
  // five); the layer target's set, F2B's last-layer set and the culling set are written by
  // their first user.
  struct LoopSets {
    VkDescriptorSet geometry[2] = {};  // scene, storage
    VkDescriptorSet step[2] = {};      // layer target (F2B) or empty, storage
    VkDescriptorSet cull[2][2] = {};   // per parity: box samples / predicates i, i + 1 / cullable, storage
    VkDescriptorSet last = {};         // F2B geometry passes' set 2: the last layer's depth image
    bool stepImageWritten = false, lastWritten = false, cullWritten[2] = {false, false};
  };
  struct GeometryPipeline {
    VkPipeline pipeline;
    PeelDepth depth;
    std::string kind;  // the pass name's last part (the shader's stem)
  };
  uint32_t geometryPassesPerIteration() const { return static_cast<uint32_t>(row_.iteration.size()); }
  bool loops() const { return row_.iterationStep[0] != 0; }
  bool zbuffer() const;  // a hardware depth test finds the next layer (the F2B family)
  VkPipeline stepPipeline(const std::string& shader);
  /// `firstLayer`: F2B's first iteration (peel_f2b_first.frag: nothing peeled, no test).
  GeometryPipeline geometryPipeline(const PeelGeometryPass& gp, bool firstLayer = false);
  /// The unrolled loop (peel_loop.cpp): reset, init passes and step, every iteration's
  /// geometry passes, step and (culling) box test and combine, the final passes.
  void addLoopPasses(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h);
  // Culling (thesis 6.4, peel_cull.cpp): the boxes, the query pool, the predicate buffers;
  // after iteration i, the box test against the peeled depth and the combine dispatch.
  void setUpCulling(graph::Graph& g, const SceneGpu& scene,
                    std::vector<std::pair<graph::BufferHandle, uint32_t>>& fills);
  void addCullPasses(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h, uint32_t iteration,
                     const std::shared_ptr<LoopSets>& sets);
  void recordScene(VkCommandBuffer cmd, const SceneGpu& scene, bool culled, VkBuffer objectPredicates) const;
  /// Dynamic trim: the parameter words and the state copied into fillWords before the loop.
  void addDynInputPass(graph::Graph& g);

  const PeelRow& row_;
  PeelLayout layout_;
  graph::ImageHandle depth_, target_;  // Z-buffer variants' depth, F2B's layer target
  graph::ImageHandle last_;            // F2B: the last layer's depth bits (R32UI), step -> geometry pass
  VkPipeline boxPipeline_ = VK_NULL_HANDLE, combinePipeline_ = VK_NULL_HANDLE;
  PeelVariant variant_;
  uint32_t maxIterations_ = 1;
  bool culling_ = false;
  bool composite_ = false;
  bool trim_ = false;
  bool trimSet_ = false;  // rule and plane given by buildTrim (else from the parameters)
  TrimRule trimRule_ = TrimRule::Parity;
  ClipDepth trimClip_;
  std::unique_ptr<gpu::DescriptorSetLayout> imageLayout_, cullLayout_, lastLayout_;
  std::unique_ptr<gpu::PipelineLayout> stepLayout_, cullCombineLayout_;
  std::unique_ptr<gpu::PipelineLayout> f2bGeometryLayout_;  // scene, storage, the last layer's image (F2B)
  std::unique_ptr<gpu::Buffer> boxes_, cullable_;
  std::unique_ptr<gpu::QueryPool> boxQueries_;            // one occlusion query per object (culling)
  graph::BufferHandle objectPredicates_[2], boxResults_;  // iteration i's predicates: [i % 2]
  uint32_t objects_ = 0;
  const gpu::Buffer* dynParams_ = nullptr;  // buildDynTrim's inputs
  graph::BufferHandle dynState_;
  uint64_t dynStateBytes_ = 0;
  std::vector<uint32_t> cullableHost_;
  gpu::MemoryAccount own_;
};

}  // namespace strata::passes
