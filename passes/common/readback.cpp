#include "common/readback.h"

#include <cstring>

#include "core/error.h"
#include "gpu/graph_executor.h"

namespace strata::passes {

Readback::Readback(gpu::Context& ctx, graph::Graph& g, graph::ImageHandle image, const std::string& name) {
  const graph::Resource& res = g.resource(image);
  if (res.image.format != VK_FORMAT_R8G8B8A8_UNORM) throw Error("readback: '" + res.name + "' is not RGBA8");
  width_ = res.image.width;
  height_ = res.image.height;
  const VkDeviceSize bytes = static_cast<VkDeviceSize>(width_) * height_ * 4;
  host_ = std::make_unique<gpu::Buffer>(
      ctx, gpu::BufferInfo{name + ".host", bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryKind::HostVisible});
  handle_ = g.importBuffer(name + ".host", {bytes});
  struct Data {
    graph::ImageHandle src;
    graph::BufferHandle dst;
  };
  const uint32_t w = width_, h = height_;
  g.addPass<Data>(
      name,
      [&](graph::PassBuilder& b, Data& d) {
        d.src = b.read(image, graph::Access::TransferSrc);
        d.dst = b.write(handle_, graph::Access::TransferDst);
      },
      [w, h](const Data& d, graph::PassContext& pc) {
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {w, h, 1};
        vkCmdCopyImageToBuffer(pc.cmd(), pc.image(d.src), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, pc.buffer(d.dst), 1,
                               &region);
      });
  // The host reads the copy after the fence: the graph's final barrier makes it available.
  g.releaseAs(handle_, graph::Access::HostRead);
}

void Readback::bind(gpu::GraphExecutor& ex) const { ex.bind(handle_, *host_); }

ImageRGBA8 Readback::image() const {
  ImageRGBA8 img;
  img.width = width_;
  img.height = height_;
  img.pixels.resize(static_cast<size_t>(width_) * height_ * 4);
  std::memcpy(img.pixels.data(), host_->mapped(), img.pixels.size());
  return img;
}

}  // namespace strata::passes
