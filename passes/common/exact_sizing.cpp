#include "common/exact_sizing.h"

#include <algorithm>
#include <cstring>

#include "common/fragment_capture.h"
#include "gpu/graph_executor.h"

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
    addGeometryPass(g, scene, h, "sizing.count", "count.frag", {{pixelWords, graph::Access::StorageReadWriteFragment}});
    g.markOutput(pixelWords);
  }
  uint64_t bytesNeeded(uint64_t, uint32_t, uint32_t) const override { return 0; }
};

}  // namespace

uint64_t countFragments(gpu::Context& ctx, const SceneGpu& scene, uint32_t bound) {
  CountOnly counter(ctx);
  graph::Graph g;
  const auto h = scene.importInto(g);
  counter.capture(g, scene, h);
  gpu::GraphExecutor ex(ctx, g);
  scene.bind(ex, h);
  ex.run();
  const auto bytes = ex.transientBuffer(counter.pixelWords).download();
  uint64_t total = 0;
  for (size_t i = 0; i + 4 <= bytes.size(); i += 4) {
    uint32_t c;
    std::memcpy(&c, bytes.data() + i, 4);
    total += std::min(c, bound);
  }
  return total;
}

}  // namespace strata::passes
