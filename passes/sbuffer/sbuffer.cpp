#include "sbuffer/sbuffer.h"

#include <algorithm>

#include "common/exact_sizing.h"
#include "core/error.h"
#include "core/parameter_error.h"
#include "gpu/shader_names.h"

namespace strata::passes {

SBufferMethod::SBufferMethod(gpu::Context& ctx, const MethodParams& p, bool forcePixelHash)
    : FragmentCapture(ctx, "sbuffer", p), tileHash_(p.tileHash && !forcePixelHash) {
  if (p.keepNearest) {
    // kb_ab_* (thesis 7.2): the k nearest selected from the full A-buffer at resolve.
    keep_ = p.k;
    keepInResolve_ = true;
  }
  if (p.counters == 0) throw ParameterError("MethodParams::counters", "the S-buffer needs at least one shared counter");
  if (tileHash_ && (p.counterTile == 0 || p.counterTile > 64))
    throw ParameterError("MethodParams::counterTile", "the S-buffer's counter tile must be 1..64 pixels on a side");
  storageSpec_.set(abi::kSpecCounters, p.counters);
  storageSpec_.set(abi::kSpecCounterHash, tileHash_ ? 1u : 0u);
  storageSpec_.set(abi::kSpecCounterTile, tileHash_ ? p.counterTile : 8u);  // never 0: a divisor
}

uint64_t SBufferMethod::tiles(uint32_t w, uint32_t h) const {
  const uint64_t t = std::max<uint32_t>(params_.counterTile, 1);
  return ((w + t - 1) / t) * ((h + t - 1) / t);
}

void SBufferMethod::prepare(const SceneGpu& scene) { capacity_ = countExact(scene); }

void SBufferMethod::capture(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) {
  if (capacity_ == 0) prepare(scene);
  setCapacity(capacity_, name_, "exact storage of one frame's fragments");
  const uint32_t pixels = scene.width() * scene.height();
  pixelWords = g.createBuffer("sbuffer.counts", {uint64_t(pixels) * 4});
  // Eq. 5.1: p.address per pixel. Tile hash: the tile's address per tile (the pixel's
  // local offset replaces its count in pixelWords).
  const uint64_t tileCount = tiles(scene.width(), scene.height());
  linkWords = g.createBuffer(tileHash_ ? "sbuffer.tile_addresses" : "sbuffer.addresses",
                             {(tileHash_ ? tileCount : uint64_t(pixels)) * 4});
  sharedCounters = g.createBuffer("sbuffer.shared_counters", {uint64_t(2 * params_.counters + 1) * 4});
  createNodes(g, "sbuffer.nodes", capacity_);
  createStats(g);
  using graph::Access;
  addClearPass(g, "sbuffer.clear", {{pixelWords, 0u}, {sharedCounters, 0u}, {statsBuffer, 0u}});
  addGeometryPass(g, scene, h, "sbuffer.count", gpu::shader("count.frag"),
                  {{pixelWords, Access::StorageReadWriteFragment}});
  // eq. 5.1: p.address = atomicAdd(C(H(p)), p.counter) for every non-empty pixel; tile
  // hash: local offsets inside each tile, then one atomicAdd(C(H(t)), tile total) per tile.
  const uint32_t items = tileHash_ ? static_cast<uint32_t>(tileCount) : pixels;
  addComputePass(g, "sbuffer.offsets", gpu::shader("sbuffer_offsets.comp"),
                 // Read-write for eq. 5.1 too: the shader's tile branch writes the counts, and
                 // synchronization validation judges static accesses, not the branch taken.
                 {{pixelWords, Access::StorageReadWriteCompute},
                  {linkWords, Access::StorageWriteCompute},
                  {sharedCounters, Access::StorageReadWriteCompute}},
                 (items + 255) / 256, {items, scene.width(), scene.height()});
  // Prefix sums of the S counters, forward for G1 and inverse for G2 (eq. 5.2).
  addComputePass(g, "sbuffer.counters", gpu::shader("sbuffer_counters.comp"),
                 {{sharedCounters, Access::StorageReadWriteCompute}, {statsBuffer, Access::StorageReadWriteCompute}}, 1,
                 {});
  // Eq. 5.1 advances p.address (linkWords), the tile hash the local offset (pixelWords).
  std::vector<Use> storeUses = {{tileHash_ ? pixelWords : linkWords, Access::StorageReadWriteFragment},
                                {sharedCounters, Access::StorageReadFragment},
                                {nodes, Access::StorageWriteFragment},
                                {statsBuffer, Access::StorageReadWriteFragment}};
  if (tileHash_) storeUses.push_back({linkWords, Access::StorageReadFragment});
  addGeometryPass(g, scene, h, "sbuffer.store", gpu::shader("sbuffer_store.frag"), std::move(storeUses));
}

uint64_t SBufferMethod::bytesNeeded(uint64_t fragments, uint32_t w, uint32_t h) const {
  // Eq. 5.1: count + address per pixel; tile hash: one word per pixel + one per tile.
  const uint64_t perPixel = tileHash_ ? uint64_t(w) * h * 4 + tiles(w, h) * 4 : uint64_t(w) * h * 8;
  return perPixel + fragments * 16 + (2ull * params_.counters + 1) * 4;
}

}  // namespace strata::passes
