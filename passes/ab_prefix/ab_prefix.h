// ab_prefix (PreCalc, thesis 2.4.2 and 5.2, [110]): a count pass, a parallel exclusive
// prefix sum over every pixel (empty ones too), and a store pass into exactly F nodes.
#pragma once

#include "common/fragment_capture.h"

namespace strata::passes {

class AbPrefixMethod final : public FragmentCapture {
 public:
  AbPrefixMethod(gpu::Context& ctx, const MethodParams& p);
  void prepare(const SceneGpu& scene) override;
  void capture(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) override;
  uint64_t bytesNeeded(uint64_t fragments, uint32_t w, uint32_t h) const override;
  uint64_t capacity() const { return capacity_; }

 private:
  uint64_t capacity_ = 0;
  std::unique_ptr<gpu::DescriptorSetLayout> scanLayout_;
  std::unique_ptr<gpu::PipelineLayout> scanPipelineLayout_;
};

}  // namespace strata::passes
