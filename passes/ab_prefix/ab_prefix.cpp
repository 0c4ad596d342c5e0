#include "ab_prefix/ab_prefix.h"

#include "common/exact_sizing.h"
#include "core/error.h"
#include "gpu/graph_executor.h"
#include "gpu/shader_names.h"

namespace strata::passes {

AbPrefixMethod::AbPrefixMethod(gpu::Context& ctx, const MethodParams& p) : FragmentCapture(ctx, "ab_prefix", p) {
  if (p.keepNearest) {
    // kb_ab_* (thesis 7.2): the k nearest selected from the full A-buffer at resolve.
    keep_ = p.k;
    keepInResolve_ = true;
  }
  scanLayout_ = std::make_unique<gpu::DescriptorSetLayout>(
      ctx, std::vector<gpu::Binding>{
               {abi::kBindingPrefixInput, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
               {abi::kBindingPrefixOutput, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
               {abi::kBindingPrefixBlocks, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT}});
  scanPipelineLayout_ = std::make_unique<gpu::PipelineLayout>(
      ctx, std::vector<VkDescriptorSetLayout>{scanLayout_->handle()}, 8, VK_SHADER_STAGE_COMPUTE_BIT);
}

void AbPrefixMethod::prepare(const SceneGpu& scene) { capacity_ = countExact(scene); }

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
  addGeometryPass(g, scene, h, "ab_prefix.count", gpu::shader("count.frag"),
                  {{pixelWords, graph::Access::StorageReadWriteFragment}});

  // Exclusive prefix sum over all W*H counts (thesis 5.1.1, the offsets of eq. 5.1 over every
  // pixel): three passes, one dispatch each, whose declarations give the barriers between them.
  // scan_blocks: each block of 1024 counts scanned, its total into block_sums; scan_sums: the
  // block totals scanned in one workgroup; add_bases: each block's base added to its offsets.
  struct Phase {
    const char* name;
    uint32_t groups;
    graph::Access counts, offsets, sums;  // Access::Count: not touched
  };
  using graph::Access;
  const Phase phases[3] = {
      {"ab_prefix.scan_blocks", blocks, Access::StorageReadCompute, Access::StorageWriteCompute,
       Access::StorageWriteCompute},
      {"ab_prefix.scan_sums", 1, Access::Count, Access::Count, Access::StorageReadWriteCompute},
      {"ab_prefix.add_bases", blocks, Access::Count, Access::StorageReadWriteCompute, Access::StorageReadCompute}};
  const graph::BufferHandle counts = pixelWords, offsets = linkWords;
  // The workgroup scan from subgroup scans where compute shaders have subgroup arithmetic
  // (two barriers per block instead of 17), else the Hillis-Steele scan in shared memory.
  const auto scanShader =
      ctx_.subgroupArithmeticInCompute() ? gpu::shader("prefix_sum_subgroup.comp") : gpu::shader("prefix_sum.comp");
  for (uint32_t phase = 0; phase < 3; ++phase) {
    pipelines_.push_back(std::make_unique<gpu::Pipeline>(ctx_, scanShader, scanPipelineLayout_->handle(),
                                                         gpu::SpecConstants().set(abi::kSpecPhase, phase)));
    const VkPipeline pipeline = pipelines_.back()->handle();
    const Phase ph = phases[phase];
    struct Data {};
    g.addPass<Data>(
        ph.name,
        [&](graph::PassBuilder& b, Data&) {
          for (const auto& [buf, a] : {std::pair{counts, ph.counts}, {offsets, ph.offsets}, {blockSums, ph.sums}}) {
            if (a == Access::Count) continue;
            if (graph::isWrite(a))
              b.write(buf, a);
            else
              b.read(buf, a);
          }
        },
        [this, counts, offsets, blockSums, pipeline, ph, pixels, blocks](const Data&, graph::PassContext& pc) {
          auto& vk = gpu::vulkan(pc);
          const VkDescriptorSet set = vk.allocateSet(*scanLayout_);
          // A binding the phase does not touch gets a buffer it declared (never read there).
          auto bound = [&](graph::BufferHandle buf) { return pc.buffer(pc.declares(buf) ? buf : blockSums); };
          gpu::DescriptorWriter()
              .buffer(abi::kBindingPrefixInput, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, bound(counts))
              .buffer(abi::kBindingPrefixOutput, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, bound(offsets))
              .buffer(abi::kBindingPrefixBlocks, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(blockSums))
              .update(ctx_, set);
          const VkCommandBuffer cmd = pc.cmd();
          const uint32_t push[2] = {pixels, blocks};
          vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
          vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, scanPipelineLayout_->handle(), 0, 1, &set, 0,
                                  nullptr);
          vkCmdPushConstants(cmd, scanPipelineLayout_->handle(), VK_SHADER_STAGE_COMPUTE_BIT, 0, 8, push);
          vkCmdDispatch(cmd, ph.groups, 1, 1);
        });
  }

  addGeometryPass(g, scene, h, "ab_prefix.store", gpu::shader("ab_prefix_store.frag"),
                  {{linkWords, graph::Access::StorageReadWriteFragment},
                   {nodes, graph::Access::StorageWriteFragment},
                   {statsBuffer, graph::Access::StorageReadWriteFragment}});
}

uint64_t AbPrefixMethod::bytesNeeded(uint64_t fragments, uint32_t w, uint32_t h) const {
  return uint64_t(w) * h * 8 + fragments * 16;
}

}  // namespace strata::passes
