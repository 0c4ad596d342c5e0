// Depth peeling and its coplanarity-aware (z-fighting) variants as one pass node each
// (thesis 2.4.2 and chapter 6): F2B, DUAL, BUN; F2B-2P, F2B-3P, DUAL-2P (Alg. 6.3);
// F2B-LL, DUAL-LL (Alg. 6.4); BUN-LL (6.2.4); F2B-FP, DUAL-FP, F2B-KB (Alg. 6.5).
//
// Every multi-pass variant runs its iterations inside its node: iteration i is recorded
// under conditional rendering on the count of pixels the previous iteration left to peel,
// so the loop ends on the GPU without a CPU round trip; the bound `maxPasses` on geometry
// passes caps it and the pixels left unpeeled at the bound are counted and reported.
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

namespace strata::passes {

// Trim variants (thesis 8.1.2; passes/peel/trim_peel.h says what they compute): TrimF2b,
// TrimDual peel until every pixel has its answer; Trim2pass is Alg. 8.9 + 8.10.
enum class PeelVariant {
  F2b,
  Dual,
  Bun,
  F2b2p,
  F2b3p,
  Dual2p,
  F2bLl,
  DualLl,
  BunLl,
  F2bFp,
  DualFp,
  F2bKb,
  TrimF2b,
  TrimDual,
  Trim2pass
};

class PeelMethod final : public FragmentCapture {
 public:
  PeelMethod(gpu::Context& ctx, const MethodParams& p, PeelVariant v);
  ~PeelMethod() override;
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
  /// Object-iterations the culling skipped in the last run (0 without culling).
  static uint32_t culledObjectIterations(const CaptureStats& s) { return s.culledDraws; }
  /// Trim variants: the per-pixel pick buffer (uvec2 per pixel, engine/scene/trim.h) that
  /// build() writes beside the image; invalid for the other variants.
  bool isTrim() const { return trim_; }
  graph::BufferHandle trimPicks;

 private:
  struct Shape {
    bool zbuffer;              // hardware depth test finds the next layer (F2B family)
    uint32_t initPasses;       // geometry passes before the loop
    uint32_t perIteration;     // geometry passes per iteration
    bool terminalIteration;    // Z-buffer variants: one more iteration finds nothing left
    bool loop;                 // multi-pass (BUN and BUN-LL are not)
    uint32_t finalPasses = 0;  // geometry passes after the loop (trim: the shade pass)
  };
  static Shape shapeOf(PeelVariant v);

  void recordScene(VkCommandBuffer cmd, const SceneGpu& scene, bool culled, VkBuffer objectPredicates) const;

  PeelVariant variant_;
  Shape shape_;
  uint32_t maxIterations_ = 1;
  uint32_t buckets_ = 1;
  uint32_t stateWords_ = 16;
  uint32_t slotFragments_ = 0;
  uint32_t arrayLength_ = 0;
  bool culling_ = false;
  bool composite_ = false;
  bool trim_ = false;
  bool trimSet_ = false;  // rule and plane given by buildTrim (else from the parameters)
  TrimRule trimRule_ = TrimRule::Parity;
  ClipDepth trimClip_;
  std::unique_ptr<gpu::DescriptorSetLayout> imageLayout_, cullLayout_;
  std::unique_ptr<gpu::PipelineLayout> stepLayout_, cullCombineLayout_;
  std::unique_ptr<gpu::Buffer> boxes_, cullable_;
  VkQueryPool boxPool_ = VK_NULL_HANDLE;
  graph::BufferHandle objectPredicates_, boxResults_;
  uint32_t objects_ = 0;
  std::vector<uint32_t> cullableHost_;
  gpu::MemoryAccount own_;
};

}  // namespace strata::passes
