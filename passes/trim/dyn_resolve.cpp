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
        const VkDescriptorSet set0 = vk.allocateSet(resolveLayout_);
        gpu::DescriptorWriter wr;
        wr.storageImage(abi::kBindingResolveImage, pc.view(d.image));
        wr.buffer(abi::kBindingResolvePicks, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(d.picks));
        // Host-written between runs (visible at submission), so the graph does not track it.
        wr.buffer(abi::kBindingResolveTrimParams, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, params.handle());
        wr.buffer(abi::kBindingResolveDynState, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pc.buffer(d.state));
        wr.update(ctx_, set0);
        recordResolveDispatch(pc, pipeline, set0, glm::vec4(glm::vec3(scene.background()), 1.0f), w, hgt, 0);
      });
  return {out.image, {}, out.picks, {}};
}

}  // namespace strata::passes
