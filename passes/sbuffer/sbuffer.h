// sbuffer (thesis chapter 5): count pass, memory referencing through S shared counters
// chosen by H(p) = p mod S (eq. 5.1) with inverse mapping for the second half (eq. 5.2),
// a node buffer of exactly F, store pass. S is a parameter (the thesis peaks near 30).
#pragma once

#include "common/fragment_capture.h"

namespace strata::passes {

class SBufferMethod final : public FragmentCapture {
 public:
  SBufferMethod(gpu::Context& ctx, const MethodParams& p);
  void prepare(const SceneGpu& scene) override;
  void capture(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) override;
  uint64_t bytesNeeded(uint64_t fragments, uint32_t w, uint32_t h) const override;

 private:
  uint64_t capacity_ = 0;
};

}  // namespace strata::passes
