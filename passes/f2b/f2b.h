// f2b: front-to-back depth peeling (thesis 2.4.2). One geometry pass per layer: the depth
// test keeps the nearest fragment behind the layer peeled last; a compute step appends it to
// the pixel's layers. Iterations after the first run under conditional rendering on the
// previous iteration's peeled-pixel count, so the loop ends on the GPU without a CPU round
// trip; `maxPasses` bounds it and reaching it is reported. Fragments at equal depth are
// peeled once: f2b misses all but one of them, as the thesis describes.
#pragma once

#include <algorithm>
#include <memory>

#include "common/fragment_capture.h"

namespace strata::passes {

class F2bMethod final : public FragmentCapture {
 public:
  F2bMethod(gpu::Context& ctx, const MethodParams& p);
  ~F2bMethod() override;
  void capture(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) override;
  uint64_t bytesNeeded(uint64_t fragments, uint32_t w, uint32_t h) const override;
  /// Iterations that peeled a layer, plus the one that found nothing left (conditional
  /// rendering skips the rest), at most maxPasses.
  uint32_t geometryPassesRun(const CaptureStats& s) const override { return std::min(s.nodeCounter + 1, maxPasses_); }
  uint32_t maxPasses() const { return maxPasses_; }

 private:
  uint32_t maxPasses_;
  std::unique_ptr<gpu::DescriptorSetLayout> imageLayout_;
  std::unique_ptr<gpu::PipelineLayout> storeLayout_;
};

}  // namespace strata::passes
