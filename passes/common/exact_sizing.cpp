#include "common/exact_sizing.h"

#include <algorithm>
#include <cstring>

#include "common/fragment_capture.h"
#include "gpu/graph_executor.h"
#include "gpu/shader_names.h"

namespace strata::passes {
namespace {

// Only the count pass of PreCalc / the S-buffer.
class CountOnly final : public FragmentCapture {
 public:
  explicit CountOnly(gpu::Context& ctx) : FragmentCapture(ctx, "count", MethodParams{}) {}
  void capture(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) override {
    pixelWords = g.createBuffer("sizing.counts", {uint64_t(scene.width()) * scene.height() * 4});
    createStats(g);
    addClearPass(g, "sizing.clear", {{pixelWords, 0u}, {statsBuffer, 0u}});
    addGeometryPass(g, scene, h, "sizing.count", gpu::shader("count.frag"),
                    {{pixelWords, graph::Access::StorageReadWriteFragment}});
  }
  uint64_t bytesNeeded(uint64_t, uint32_t, uint32_t) const override { return 0; }
};

}  // namespace

SizingGraph::SizingGraph(gpu::Context& ctx, const SceneGpu& scene) : ctx_(ctx), scene_(scene) {
  handles_ = scene.importInto(graph_);
  counter_ = std::make_unique<CountOnly>(ctx);
  counter_->capture(graph_, scene, handles_);
  const VkDeviceSize bytes = VkDeviceSize(scene.width()) * scene.height() * 4;
  host_ = std::make_unique<gpu::Buffer>(
      ctx, gpu::BufferInfo{"sizing.host", bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryKind::HostVisible});
  hostHandle_ = graph_.importBuffer("sizing.host", {bytes});
  struct Data {
    graph::BufferHandle src, dst;
  };
  const graph::BufferHandle counts = counter_->pixelWords;
  graph_.addPass<Data>(
      "sizing.readback",
      [&](graph::PassBuilder& b, Data& d) {
        d.src = b.read(counts, graph::Access::TransferSrc);
        d.dst = b.write(hostHandle_, graph::Access::TransferDst);
      },
      [bytes](const Data& d, graph::PassContext& pc) {
        const VkBufferCopy region{0, 0, bytes};
        vkCmdCopyBuffer(pc.cmd(), pc.buffer(d.src), pc.buffer(d.dst), 1, &region);
      });
  graph_.releaseAs(hostHandle_, graph::Access::HostRead);
}

SizingGraph::~SizingGraph() = default;

uint64_t SizingGraph::run(uint32_t bound) {
  gpu::GraphExecutor ex(ctx_, graph_);
  scene_.bind(ex, handles_);
  ex.bind(hostHandle_, *host_);
  ex.run();
  const auto* words = static_cast<const uint32_t*>(host_->mapped());
  const size_t n = size_t(scene_.width()) * scene_.height();
  uint64_t total = 0;
  for (size_t i = 0; i < n; ++i) total += std::min(words[i], bound);
  return total;
}

uint64_t countFragments(gpu::Context& ctx, const SceneGpu& scene, uint32_t bound) {
  return SizingGraph(ctx, scene).run(bound);
}

}  // namespace strata::passes
