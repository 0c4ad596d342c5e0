#include "common/buffer_readback.h"

#include <cstring>

#include "core/error.h"
#include "gpu/graph_executor.h"

namespace strata::passes {

BufferReadback::BufferReadback(gpu::Context& ctx, graph::Graph& g, graph::BufferHandle buffer, uint64_t bytes,
                               const std::string& name) {
  const graph::Resource& res = g.resource(buffer);
  bytes_ = bytes ? bytes : res.buffer.size;
  if (bytes_ > res.buffer.size)
    throw Error("readback: " + std::to_string(bytes_) + " bytes asked of '" + res.name + "', which holds " +
                std::to_string(res.buffer.size));
  host_ = std::make_unique<gpu::Buffer>(
      ctx, gpu::BufferInfo{name + ".host", bytes_, VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryKind::HostVisible});
  handle_ = g.importBuffer(name + ".host", {bytes_});
  struct Data {
    graph::BufferHandle src, dst;
  };
  const uint64_t n = bytes_;
  g.addPass<Data>(
      name,
      [&](graph::PassBuilder& b, Data& d) {
        d.src = b.read(buffer, graph::Access::TransferSrc);
        d.dst = b.write(handle_, graph::Access::TransferDst);
      },
      [n](const Data& d, graph::PassContext& pc) {
        const VkBufferCopy region{0, 0, n};
        vkCmdCopyBuffer(pc.cmd(), pc.buffer(d.src), pc.buffer(d.dst), 1, &region);
      });
  // The host reads the copy after the fence: the graph's final barrier makes it available
  // (no barrier of the pass's own: engine/graph/README.md, "Released buffers").
  g.releaseAs(handle_, graph::Access::HostRead);
}

void BufferReadback::bind(gpu::GraphExecutor& ex) const { ex.bind(handle_, *host_); }

std::vector<uint8_t> BufferReadback::bytes() const {
  std::vector<uint8_t> out(bytes_);
  std::memcpy(out.data(), host_->mapped(), out.size());
  return out;
}

std::vector<uint32_t> BufferReadback::words() const {
  std::vector<uint32_t> out(bytes_ / 4);
  std::memcpy(out.data(), host_->mapped(), out.size() * 4);
  return out;
}

}  // namespace strata::passes
