// sbuffer (thesis chapter 5): count pass, memory referencing through S shared counters
// chosen by a hash H with inverse mapping for the second half (eq. 5.2), a node buffer of
// exactly F, store pass. S is a parameter (the thesis peaks near 30). H is either eq. 5.1's
// p mod S (`sbuffer_eq51`, or MethodParams::tileHash = false) or, by default, the
// screen-tile hash of shaders/include/sbuffer_hash.glsl (tile mod S, the tile's pixels
// together), which needs one word per pixel instead of two.
#pragma once

#include "common/fragment_capture.h"

namespace strata::passes {

class SBufferMethod final : public FragmentCapture {
 public:
  /// `forcePixelHash`: eq. 5.1's H(p) = p mod S whatever the parameters say (sbuffer_eq51).
  SBufferMethod(gpu::Context& ctx, const MethodParams& p, bool forcePixelHash = false);
  void prepare(const SceneGpu& scene) override;
  void capture(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) override;
  uint64_t bytesNeeded(uint64_t fragments, uint32_t w, uint32_t h) const override;

 private:
  uint64_t tiles(uint32_t w, uint32_t h) const;
  uint64_t capacity_ = 0;
  bool tileHash_ = true;
};

}  // namespace strata::passes
