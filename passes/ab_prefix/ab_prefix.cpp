#include "ab_prefix/ab_prefix.h"

#include "common/exact_sizing.h"
#include "core/error.h"
#include "gpu/graph_executor.h"

namespace strata::passes {

AbPrefixMethod::AbPrefixMethod(gpu::Context& ctx, const MethodParams& p) : FragmentCapture(ctx, "ab_prefix", p) {
  if (p.keepNearest) {
    // kb_ab_* (thesis 7.2): the k nearest selected from the full A-buffer at resolve.
    keep_ = p.k;
    keepInResolve_ = true;
  }
  scanLayout_ = std::make_unique<gpu::DescriptorSetLayout>(
      ctx, std::vector<gpu::Binding>{{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
                                     {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
                                     {2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT}});
  scanPipelineLayout_ = std::make_unique<gpu::PipelineLayout>(
      ctx, std::vector<VkDescriptorSetLayout>{scanLayout_->handle()}, 8, VK_SHADER_STAGE_COMPUTE_BIT);
}

void AbPrefixMethod::prepare(const SceneGpu& scene) { capacity_ = countFragments(ctx_, scene); }

void AbPrefixMethod::capture(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) {
  if (capacity_ == 0) prepare(scene);
  setCapacity(capacity_, name_, "exact storage of one frame's fragments");
  const uint32_t pixels = scene.width() * scene.height();
  const uint32_t blocks = (pixels + 1023) / 1024;
  pixelWords = g.createBuffer("ab_prefix.counts", {uint64_t(pixels) * 4});
  linkWords = g.createBuffer("ab_prefix.offsets", {uint64_t(pixels) * 4});
  createNodes(g, "ab_prefix.nodes", capacity_);
  const graph::BufferHandle blockSums = g.createBuffer("ab_prefix.block_sums", {uint64_t(blocks + 1) * 4});
  createStats(g);
  addClearPass(g, "ab_prefix.clear", {{pixelWords, 0u}, {statsBuffer, 0u}});
  addGeometryPass(g, scene, h, "ab_prefix.count", "count.frag",
                  {{pixelWords, graph::Access::StorageReadWriteFragment}});

  // Exclusive prefix sum over all W*H counts: three dispatches with barriers between them.
  for (uint32_t phase = 0; phase < 3; ++phase)
    pipelines_.push_back(std::make_unique<gpu::Pipeline>(ctx_, "prefix_sum.comp", scanPipelineLayout_->handle(),
                                                         gpu::SpecConstants().set(0, phase)));
  const VkPipeline phases[3] = {pipelines_[pipelines_.size() - 3]->handle(),
                                pipelines_[pipelines_.size() - 2]->handle(),
                                pipelines_[pipelines_.size() - 1]->handle()};
  struct Data {};
  const graph::BufferHandle counts = pixelWords, offsets = linkWords;
  g.addPass<Data>(
      "ab_prefix.prefix_sum",
      [&](graph::PassBuilder& b, Data&) {
        b.read(counts, graph::Access::StorageReadCompute);
        b.write(offsets, graph::Access::StorageReadWriteCompute);
        b.write(blockSums, graph::Access::StorageReadWriteCompute);
      },
      [this, counts, offsets, blockSums, phases, pixels, blocks](const Data&, graph::PassContext& pc) {
        auto& vk = gpu::vulkan(pc);
        const VkDescriptorSet set = vk.allocateSet(*scanLayout_);
        gpu::DescriptorWriter()
            .buffer(0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(counts))
            .buffer(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(offsets))
            .buffer(2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(blockSums))
            .update(ctx_, set);
        const VkCommandBuffer cmd = pc.cmd();
        const uint32_t push[2] = {pixels, blocks};
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, scanPipelineLayout_->handle(), 0, 1, &set, 0,
                                nullptr);
        vkCmdPushConstants(cmd, scanPipelineLayout_->handle(), VK_SHADER_STAGE_COMPUTE_BIT, 0, 8, push);
        const uint32_t groups[3] = {blocks, 1, blocks};
        for (int ph = 0; ph < 3; ++ph) {
          constexpr VkAccessFlags2 rw = VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
          if (ph)
            gpu::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, rw, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                               rw);
          vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, phases[ph]);
          vkCmdDispatch(cmd, groups[ph], 1, 1);
        }
      });

  addGeometryPass(g, scene, h, "ab_prefix.store", "ab_prefix_store.frag",
                  {{linkWords, graph::Access::StorageReadWriteFragment},
                   {nodes, graph::Access::StorageWriteFragment},
                   {statsBuffer, graph::Access::StorageReadWriteFragment}});
}

uint64_t AbPrefixMethod::bytesNeeded(uint64_t fragments, uint32_t w, uint32_t h) const {
  return uint64_t(w) * h * 8 + fragments * 16;
}

}  // namespace strata::passes
