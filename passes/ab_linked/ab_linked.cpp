#include "ab_linked/ab_linked.h"

#include "core/error.h"
#include "gpu/shader_names.h"

namespace strata::passes {

AbLinkedMethod::AbLinkedMethod(gpu::Context& ctx, const MethodParams& p) : FragmentCapture(ctx, "ab_linked", p) {
  if (p.keepNearest) {
    // kb_ab_* (thesis 7.2): the k nearest selected from the full A-buffer at resolve.
    keep_ = p.k;
    keepInResolve_ = true;
  }
}

void AbLinkedMethod::capture(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) {
  const uint64_t pixels = uint64_t(scene.width()) * scene.height();
  const uint64_t capacity = pixels * params_.poolPerPixel;
  setCapacity(capacity, "MethodParams::poolPerPixel", "node pool");
  pixelWords = g.createBuffer("ab_linked.heads", {pixels * 4});
  createNodes(g, "ab_linked.nodes", capacity);
  linkWords = g.createBuffer("ab_linked.next", {capacity * 4});
  createStats(g);
  addClearPass(g, "ab_linked.clear", {{pixelWords, 0xffffffffu}, {statsBuffer, 0u}});
  addGeometryPass(g, scene, h, "ab_linked.store", gpu::shader("ab_linked_store.frag"),
                  {{pixelWords, graph::Access::StorageReadWriteFragment},
                   {nodes, graph::Access::StorageWriteFragment},
                   {linkWords, graph::Access::StorageWriteFragment},
                   {statsBuffer, graph::Access::StorageReadWriteFragment}});
}

uint64_t AbLinkedMethod::bytesNeeded(uint64_t fragments, uint32_t w, uint32_t h) const {
  return uint64_t(w) * h * 4 + fragments * 20;
}

}  // namespace strata::passes
