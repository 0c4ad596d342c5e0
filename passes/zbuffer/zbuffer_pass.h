// Z-buffer (thesis 2.4): one geometry pass, opaque shading with a depth test into a colour
// image. The nearest fragment of every pixel only: the speed floor of every other method.
#pragma once

#include <memory>

#include "gpu/pipeline.h"
#include "method.h"

namespace strata::passes {

class ZBufferMethod final : public Method {
 public:
  explicit ZBufferMethod(gpu::Context& ctx);
  graph::ImageHandle build(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) override;

  /// The depth target of the last build() (D32_SFLOAT): the frame builder tests the
  /// transparent objects' capture against it (FragmentCapture::testAgainstDepth).
  graph::ImageHandle depth;

  static constexpr VkFormat kColorFormat = VK_FORMAT_R8G8B8A8_UNORM;
  static constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;

 private:
  gpu::Context& ctx_;
  gpu::DescriptorSetLayout setLayout_;
  gpu::PipelineLayout layout_;
  gpu::Pipeline pipeline_;
};

}  // namespace strata::passes
