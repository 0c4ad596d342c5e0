// FragmentCapture::resolveDynTrim (declared in common/fragment_capture.h): the resolve pass
// of the dynamic trim effect, resolve_<capture>_trimdyn.comp, on the capture's storage.
#include "common/fragment_capture.h"
#include "gpu/graph_executor.h"

namespace strata::passes {

using graph::Access;

ResolveOutputs FragmentCapture::resolveDynTrim(graph::Graph& g, const SceneGpu& scene, const gpu::Buffer& params,
                                               graph::BufferHandle state) {
  if (!keepsFragments() || !keepsPrimitiveIds())
    throw InputError(name_, "no dynamic trim variant (the method keeps no fragment lists with primitive ids)");
  gpu::SpecConstants spec = storageSpec_;
  spec.set(abi::kSpecMaxFragments, params_.maxResolve);
  if (keepInResolve_) spec.set(abi::kSpecKeepNearest, keep_);
  const std::string shader = "resolve_" + fetchName_ + "_trimdyn.comp";
  pipelines_.push_back(std::make_unique<gpu::Pipeline>(ctx_, shader, resolveLayoutPipe_.handle(), spec));
  const VkPipeline pipeline = pipelines_.back()->handle();
  const uint32_t w = scene.width(), hgt = scene.height();
  struct Data {
    graph::ImageHandle image;
    graph::BufferHandle picks, state;
  };
  const std::string pass = (keepInResolve_ ? "kb_" : "") + name_ + ".resolve_trimdyn";
  const Data& out = g.addPass<Data>(
      pass,
      [&](graph::PassBuilder& b, Data& d) {
        for (graph::BufferHandle hnd : {pixelWords, nodes, linkWords, sharedCounters, lockWords, fillWords})
          if (hnd.valid()) b.read(hnd, Access::StorageReadCompute);
        b.write(statsBuffer, Access::StorageReadWriteCompute);
        d.state = b.write(state, Access::StorageReadWriteCompute);
        d.picks = b.write(b.createBuffer(pass + ".picks", {uint64_t(w) * hgt * 8}), Access::StorageWriteCompute);
        d.image =
            b.write(b.createImage(pass + ".image", {w, hgt, VK_FORMAT_R8G8B8A8_UNORM}), Access::StorageWriteCompute);
      },
      [this, &scene, &params, pipeline, w, hgt](const Data& d, graph::PassContext& pc) {
        auto& vk = gpu::vulkan(pc);
        const VkDescriptorSet sets[2] = {vk.allocateSet(resolveLayout_), vk.allocateSet(storageLayout_)};
        writeStorage(ctx_, sets[1], pc);
        gpu::DescriptorWriter wr;
        wr.storageImage(abi::kBindingResolveImage, pc.view(d.image));
        wr.buffer(abi::kBindingResolvePicks, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(d.picks));
        // Host-written between runs (visible at submission), so the graph does not track it.
        wr.buffer(abi::kBindingResolveTrimParams, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, params.handle());
        wr.buffer(abi::kBindingResolveDynState, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(d.state));
        wr.update(ctx_, sets[0]);
        const VkCommandBuffer cmd = pc.cmd();
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, resolveLayoutPipe_.handle(), 0, 2, sets, 0,
                                nullptr);
        struct {
          float bg[4];
          uint32_t width, height, layer, pad;
        } push{{scene.background().r, scene.background().g, scene.background().b, 1.0f}, w, hgt, 0, 0};
        vkCmdPushConstants(cmd, resolveLayoutPipe_.handle(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
        vkCmdDispatch(cmd, (w + 7) / 8, (hgt + 7) / 8, 1);
      });
  return {out.image, {}, out.picks, {}};
}

}  // namespace strata::passes
