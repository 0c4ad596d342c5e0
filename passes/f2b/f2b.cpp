#include "f2b/f2b.h"

#include "core/error.h"
#include "gpu/graph_executor.h"

namespace strata::passes {

using graph::Access;

F2bMethod::F2bMethod(gpu::Context& ctx, const MethodParams& p)
    : FragmentCapture(ctx, "f2b", p), maxPasses_(p.maxPasses) {
  if (maxPasses_ == 0 || maxPasses_ > 1024) throw InputError("--max-passes", "must be in 1..1024");
  fetchName_ = "kbuffer";  // the layers are stored like k-buffer slots, in depth order
  setK(maxPasses_, 0);
  claimsAll_ = true;  // peeling claims every layer; the bound on passes loses the deeper ones
  imageLayout_ = std::make_unique<gpu::DescriptorSetLayout>(
      ctx, std::vector<gpu::Binding>{{0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_SHADER_STAGE_COMPUTE_BIT}});
}

F2bMethod::~F2bMethod() = default;

void F2bMethod::capture(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) {
  const uint32_t w = scene.width(), ht = scene.height();
  const uint64_t pixels = uint64_t(w) * ht;
  pixelWords = g.createBuffer("f2b.layers", {pixels * 4});
  linkWords = g.createBuffer("f2b.last_depth", {pixels * 4});
  sharedCounters = g.createBuffer("f2b.peeled_per_pass", {uint64_t(maxPasses_ + 1) * 4});
  createNodes(g, "f2b.layers_store", pixels * maxPasses_);
  createStats(g);
  addClearPass(g, "f2b.clear", {{pixelWords, 0u}, {sharedCounters, 0u}, {statsBuffer, 0u}});

  gpu::GraphicsPipelineDesc d;
  d.vertexShader = "zbuffer.vert";
  d.fragmentShader = "f2b_peel.frag";
  d.fragmentSpec = storageSpec_;
  d.layout = geometryLayout_.handle();
  d.colorFormats = {VK_FORMAT_R32G32B32A32_UINT};
  d.depthFormat = VK_FORMAT_D32_SFLOAT;
  d.vertexStride = SceneGpu::kVertexStride;
  d.attributes = {{0, VK_FORMAT_R32G32B32_SFLOAT, 0}, {1, VK_FORMAT_R32G32B32_SFLOAT, 12}};
  pipelines_.push_back(std::make_unique<gpu::Pipeline>(ctx_, d));
  const VkPipeline peel = pipelines_.back()->handle();
  storeLayout_ = std::make_unique<gpu::PipelineLayout>(
      ctx_, std::vector<VkDescriptorSetLayout>{imageLayout_->handle(), storageLayout_.handle()}, 16,
      VK_SHADER_STAGE_COMPUTE_BIT);
  pipelines_.push_back(std::make_unique<gpu::Pipeline>(ctx_, "f2b_store.comp", storeLayout_->handle(), storageSpec_));
  const VkPipeline store = pipelines_.back()->handle();

  struct Data {
    graph::ImageHandle target, depth;
  };
  const bool conditional = ctx_.features().conditionalRendering;
  g.addPass<Data>(
      "f2b.peel",
      [&](graph::PassBuilder& b, Data& data) {
        scene.declareReads(b, h);
        data.target = b.write(b.createImage("f2b.peeled", {w, ht, VK_FORMAT_R32G32B32A32_UINT}),
                              Access::ColorAttachmentStorageGeneral);
        data.depth = b.write(b.createImage("f2b.depth", {w, ht, VK_FORMAT_D32_SFLOAT}), Access::DepthAttachmentWrite);
        declareUses(b,
                    {{pixelWords, Access::StorageReadWriteCompute},
                     {linkWords, Access::StorageReadWriteCompute},
                     {nodes, Access::StorageReadWriteCompute},
                     {sharedCounters, Access::StoragePredicateCompute}},
                    Access::StorageReadWriteCompute);
      },
      [this, &scene, peel, store, conditional, w, ht](const Data& data, graph::PassContext& pc) {
        auto& vk = gpu::vulkan(pc);
        const VkCommandBuffer cmd = pc.cmd();
        const VkDescriptorSet geo[2] = {vk.allocateSet(sceneLayout_), vk.allocateSet(storageLayout_)};
        scene.writeDescriptors(ctx_, geo[0]);
        writeStorage(ctx_, geo[1], pc);
        const VkDescriptorSet comp[2] = {vk.allocateSet(*imageLayout_), geo[1]};
        gpu::DescriptorWriter().storageImage(0, pc.view(data.target)).update(ctx_, comp[0]);
        // Between the steps of the loop: everything before is done and visible (the
        // graph only orders whole passes).
        VkMemoryBarrier2 mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
        mb.srcStageMask = mb.dstStageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
        mb.srcAccessMask = VK_ACCESS_2_MEMORY_WRITE_BIT;
        mb.dstAccessMask = VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT;
        VkDependencyInfo di{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
        di.memoryBarrierCount = 1;
        di.pMemoryBarriers = &mb;
        for (uint32_t i = 0; i < maxPasses_; ++i) {
          // Iteration i runs only if iteration i-1 peeled a pixel (predicate word i).
          const bool predicated = conditional && i > 0;
          if (predicated) {
            VkConditionalRenderingBeginInfoEXT ci{VK_STRUCTURE_TYPE_CONDITIONAL_RENDERING_BEGIN_INFO_EXT};
            ci.buffer = pc.buffer(sharedCounters);
            ci.offset = uint64_t(i) * 4;
            ctx_.cmdBeginConditionalRendering(cmd, &ci);
          }
          const VkClearColorValue empty{};  // primitive id 0: no fragment
          beginColorDepthRendering(cmd, pc.view(data.target), VK_IMAGE_LAYOUT_GENERAL, pc.view(data.depth), w, ht,
                                   empty, false);
          vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, peel);
          vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, geometryLayout_.handle(), 0, 2, geo, 0,
                                  nullptr);
          scene.recordDraws(cmd, geometryLayout_.handle());
          vkCmdEndRendering(cmd);
          vkCmdPipelineBarrier2(cmd, &di);
          vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, store);
          vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, storeLayout_->handle(), 0, 2, comp, 0, nullptr);
          const uint32_t push[4] = {w, ht, i, maxPasses_};
          vkCmdPushConstants(cmd, storeLayout_->handle(), VK_SHADER_STAGE_COMPUTE_BIT, 0, 16, push);
          vkCmdDispatch(cmd, (w + 7) / 8, (ht + 7) / 8, 1);
          if (predicated) ctx_.cmdEndConditionalRendering(cmd);
          vkCmdPipelineBarrier2(cmd, &di);
        }
      });
}

uint64_t F2bMethod::bytesNeeded(uint64_t, uint32_t w, uint32_t h) const {
  // Peeling needs two layers' worth (the target and the last depth); the stored layers
  // here serve the effects and the accuracy check.
  return uint64_t(w) * h * (16 + 4 + 4 + 4);
}

}  // namespace strata::passes
