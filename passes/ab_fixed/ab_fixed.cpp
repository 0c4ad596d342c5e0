#include "ab_fixed/ab_fixed.h"
#include "gpu/shader_names.h"

namespace strata::passes {

AbFixedMethod::AbFixedMethod(gpu::Context& ctx, const MethodParams& p) : FragmentCapture(ctx, "ab_fixed", p) {
  if (p.keepNearest) {
    // kb_ab_* (thesis 7.2): the k nearest selected from the full A-buffer at resolve.
    keep_ = p.k;
    keepInResolve_ = true;
  }
  storageSpec_.set(abi::kSpecSlots, p.slots);
}

void AbFixedMethod::capture(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) {
  const uint64_t pixels = uint64_t(scene.width()) * scene.height();
  pixelWords = g.createBuffer("ab_fixed.counts", {pixels * 4});
  createNodes(g, "ab_fixed.slots", pixels * params_.slots);
  createStats(g);
  addClearPass(g, "ab_fixed.clear", {{pixelWords, 0u}, {statsBuffer, 0u}});
  addGeometryPass(g, scene, h, "ab_fixed.store", gpu::shader("ab_fixed_store.frag"),
                  {{pixelWords, graph::Access::StorageReadWriteFragment},
                   {nodes, graph::Access::StorageWriteFragment},
                   {statsBuffer, graph::Access::StorageReadWriteFragment}});
}

uint64_t AbFixedMethod::bytesNeeded(uint64_t fragments, uint32_t w, uint32_t h) const {
  return uint64_t(w) * h * 4 + fragments * 16;
}

}  // namespace strata::passes
