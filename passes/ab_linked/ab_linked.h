// ab_linked (ABLL, thesis 2.4.2): one geometry pass; per-pixel head pointers and a node pool
// taken from one global atomic counter (the contention the thesis measures). Exact while the
// pool holds F; a full pool is counted. Pool: poolPerPixel * W * H nodes of 20 bytes.
#pragma once

#include "common/fragment_capture.h"

namespace strata::passes {

class AbLinkedMethod final : public FragmentCapture {
 public:
  AbLinkedMethod(gpu::Context& ctx, const MethodParams& p);
  void capture(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) override;
  uint64_t bytesNeeded(uint64_t fragments, uint32_t w, uint32_t h) const override;
};

}  // namespace strata::passes
