#include "sbuffer/sbuffer.h"

#include "common/exact_sizing.h"
#include "core/error.h"
#include "core/parameter_error.h"
#include "gpu/shader_names.h"

namespace strata::passes {

SBufferMethod::SBufferMethod(gpu::Context& ctx, const MethodParams& p) : FragmentCapture(ctx, "sbuffer", p) {
  if (p.keepNearest) {
    // kb_ab_* (thesis 7.2): the k nearest selected from the full A-buffer at resolve.
    keep_ = p.k;
    keepInResolve_ = true;
  }
  if (p.counters == 0) throw ParameterError("MethodParams::counters", "the S-buffer needs at least one shared counter");
  storageSpec_.set(abi::kSpecCounters, p.counters);
}

void SBufferMethod::prepare(const SceneGpu& scene) { capacity_ = countExact(scene); }

void SBufferMethod::capture(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) {
  if (capacity_ == 0) prepare(scene);
  setCapacity(capacity_, name_, "exact storage of one frame's fragments");
  const uint32_t pixels = scene.width() * scene.height();
  pixelWords = g.createBuffer("sbuffer.counts", {uint64_t(pixels) * 4});
  linkWords = g.createBuffer("sbuffer.addresses", {uint64_t(pixels) * 4});
  sharedCounters = g.createBuffer("sbuffer.shared_counters", {uint64_t(2 * params_.counters + 1) * 4});
  createNodes(g, "sbuffer.nodes", capacity_);
  createStats(g);
  using graph::Access;
  addClearPass(g, "sbuffer.clear", {{pixelWords, 0u}, {sharedCounters, 0u}, {statsBuffer, 0u}});
  addGeometryPass(g, scene, h, "sbuffer.count", gpu::shader("count.frag"),
                  {{pixelWords, Access::StorageReadWriteFragment}});
  // eq. 5.1: p.address = atomicAdd(C(H(p)), p.counter) for every non-empty pixel.
  addComputePass(g, "sbuffer.offsets", gpu::shader("sbuffer_offsets.comp"),
                 {{pixelWords, Access::StorageReadCompute},
                  {linkWords, Access::StorageWriteCompute},
                  {sharedCounters, Access::StorageReadWriteCompute}},
                 (pixels + 255) / 256, {pixels});
  // Prefix sums of the S counters, forward for G1 and inverse for G2 (eq. 5.2).
  addComputePass(g, "sbuffer.counters", gpu::shader("sbuffer_counters.comp"),
                 {{sharedCounters, Access::StorageReadWriteCompute}, {statsBuffer, Access::StorageReadWriteCompute}}, 1,
                 {});
  addGeometryPass(g, scene, h, "sbuffer.store", gpu::shader("sbuffer_store.frag"),
                  {{linkWords, Access::StorageReadWriteFragment},
                   {sharedCounters, Access::StorageReadFragment},
                   {nodes, Access::StorageWriteFragment},
                   {statsBuffer, Access::StorageReadWriteFragment}});
}

uint64_t SBufferMethod::bytesNeeded(uint64_t fragments, uint32_t w, uint32_t h) const {
  return uint64_t(w) * h * 8 + fragments * 16 + (2ull * params_.counters + 1) * 4;
}

}  // namespace strata::passes
