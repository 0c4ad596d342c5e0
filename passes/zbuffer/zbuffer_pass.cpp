#include "zbuffer/zbuffer_pass.h"

#include "gpu/graph_executor.h"
#include "gpu/shader_names.h"

namespace strata::passes {
namespace {

gpu::GraphicsPipelineDesc zbufferPipeline(VkPipelineLayout layout) {
  gpu::GraphicsPipelineDesc d;
  d.vertexShader = gpu::shader("scene_flat.vert");
  d.fragmentShader = gpu::shader("zbuffer.frag");
  d.layout = layout;
  d.colorFormats = {ZBufferMethod::kColorFormat};
  d.depthFormat = ZBufferMethod::kDepthFormat;
  d.depthTest = true;
  d.depthWrite = true;
  d.depthCompare = VK_COMPARE_OP_LESS;
  d.vertexStride = SceneGpu::kVertexStride;
  d.attributes = {{0, VK_FORMAT_R32G32B32_SFLOAT, 0}, {1, VK_FORMAT_R32G32B32_SFLOAT, 12}};
  return d;
}

}  // namespace

ZBufferMethod::ZBufferMethod(gpu::Context& ctx)
    : ctx_(ctx),
      setLayout_(ctx, SceneGpu::bindings(VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT)),
      layout_(ctx, {setLayout_.handle()}, sizeof(uint32_t)),
      pipeline_(ctx, zbufferPipeline(layout_.handle())) {}

graph::ImageHandle ZBufferMethod::build(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) {
  struct Data {
    graph::ImageHandle color, depth;
  };
  const uint32_t w = scene.width(), hgt = scene.height();
  const auto& data = g.addPass<Data>(
      "zbuffer",
      [&](graph::PassBuilder& b, Data& d) {
        scene.declareReads(b, h);
        d.color = b.write(b.createImage("zbuffer.color", {w, hgt, kColorFormat}), graph::Access::ColorAttachmentWrite);
        d.depth = b.write(b.createImage("zbuffer.depth", {w, hgt, kDepthFormat}), graph::Access::DepthAttachmentWrite);
      },
      [this, &scene, w, hgt](const Data& d, graph::PassContext& pc) {
        gpu::VulkanPassContext& vk = gpu::vulkan(pc);
        const VkDescriptorSet set = vk.allocateSet(setLayout_);
        scene.writeDescriptors(ctx_, set);
        const VkCommandBuffer cmd = pc.cmd();
        beginColorDepthRendering(cmd, pc.view(d.color), pc.view(d.depth), w, hgt,
                                 {scene.background().r, scene.background().g, scene.background().b, 1.0f},
                                 /*keepDepth=*/true);  // `depth` is read by later passes (the frame builder's)
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_.handle());
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_.handle(), 0, 1, &set, 0, nullptr);
        scene.recordDraws(cmd, layout_.handle());
        vkCmdEndRendering(cmd);
      });
  depth = data.depth;
  return data.color;
}

}  // namespace strata::passes
