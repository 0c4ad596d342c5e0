// ab_fixed (ABFP / FreePipe, thesis 2.4.2): one geometry pass into `slots` fixed slots per
// pixel; exact while f(p) <= slots, the rest counted as overflow. Memory W*H*(4 + 16*slots).
#pragma once

#include "common/fragment_capture.h"

namespace strata::passes {

class AbFixedMethod final : public FragmentCapture {
 public:
  AbFixedMethod(gpu::Context& ctx, const MethodParams& p);
  void capture(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) override;
  uint64_t bytesNeeded(uint64_t fragments, uint32_t w, uint32_t h) const override;
};

}  // namespace strata::passes
