#include "kbuffer/kplus.h"

#include "common/exact_sizing.h"
#include "core/error.h"
#include "core/parameter_error.h"
#include "gpu/shader_names.h"

namespace strata::passes {

using graph::Access;

KPlusMethod::KPlusMethod(gpu::Context& ctx, const MethodParams& p, bool heap, Sync sync)
    : FragmentCapture(ctx,
                      sync == Sync::None ? "kbuffer"
                      : heap             ? "kplus_heap"
                                         : "kplus_array",
                      p),
      sync_(sync) {
  fetchName_ = "kbuffer";
  setK(p.k, heap ? 1u : 0u);
}

void KPlusMethod::capture(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) {
  const uint64_t pixels = uint64_t(scene.width()) * scene.height();
  pixelWords = g.createBuffer(name_ + ".fill", {pixels * 4});
  lockWords = g.createBuffer(name_ + ".semaphores", {pixels * 4});
  createNodes(g, name_ + ".slots", pixels * keep_);
  createStats(g);
  addClearPass(g, name_ + ".clear", {{pixelWords, 0u}, {lockWords, 0u}, {statsBuffer, 0u}});
  const char* shader = sync_ == Sync::SpinLock    ? gpu::shader("kplus_store_lock.frag")
                       : sync_ == Sync::Interlock ? gpu::shader("kplus_store_interlock.frag")
                                                  : gpu::shader("kbuffer_store.frag");
  addGeometryPass(g, scene, h, name_ + ".store", shader,
                  {{pixelWords, Access::StorageReadWriteFragment},
                   {lockWords, Access::StorageReadWriteFragment},
                   {nodes, Access::StorageReadWriteFragment},
                   {statsBuffer, Access::StorageReadWriteFragment}});
}

uint64_t KPlusMethod::bytesNeeded(uint64_t, uint32_t w, uint32_t h) const {
  return uint64_t(w) * h * (8 + 16ull * keep_);  // bounded by k whatever the scene
}

KbMdtMethod::KbMdtMethod(gpu::Context& ctx, const MethodParams& p) : FragmentCapture(ctx, "kb_mdt", p) { setK(p.k, 0); }

void KbMdtMethod::capture(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) {
  const uint64_t pixels = uint64_t(scene.width()) * scene.height();
  linkWords = g.createBuffer("kb_mdt.keys", {pixels * keep_ * 4});
  createNodes(g, "kb_mdt.slots", pixels * keep_);
  createStats(g);
  addClearPass(g, "kb_mdt.clear", {{linkWords, 0xffffffffu}, {nodes, 0u}, {statsBuffer, 0u}});
  addGeometryPass(g, scene, h, "kb_mdt.depths", gpu::shader("kb_mdt_depth.frag"),
                  {{linkWords, Access::StorageReadWriteFragment}});
  addGeometryPass(g, scene, h, "kb_mdt.store", gpu::shader("kb_mdt_store.frag"),
                  {{linkWords, Access::StorageReadFragment}, {nodes, Access::StorageReadWriteFragment}});
}

uint64_t KbMdtMethod::bytesNeeded(uint64_t, uint32_t w, uint32_t h) const { return uint64_t(w) * h * 20ull * keep_; }

KbMdt64Method::KbMdt64Method(gpu::Context& ctx, const MethodParams& p) : FragmentCapture(ctx, "kb_mdt64", p) {
  setK(p.k, 0);
  keepsPrimitiveIds_ = false;
}

void KbMdt64Method::capture(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) {
  const uint64_t pixels = uint64_t(scene.width()) * scene.height();
  linkWords = g.createBuffer("kb_mdt64.keys", {pixels * keep_ * 8});
  createStats(g);
  addClearPass(g, "kb_mdt64.clear", {{linkWords, 0xffffffffu}, {statsBuffer, 0u}});
  addGeometryPass(g, scene, h, "kb_mdt64.store", gpu::shader("kb_mdt64_store.frag"),
                  {{linkWords, Access::StorageReadWriteFragment}});
}

uint64_t KbMdt64Method::bytesNeeded(uint64_t, uint32_t w, uint32_t h) const { return uint64_t(w) * h * 8ull * keep_; }

KPlusSBufferMethod::KPlusSBufferMethod(gpu::Context& ctx, const MethodParams& p) : FragmentCapture(ctx, "kplus_sb", p) {
  if (p.counters == 0) throw ParameterError("MethodParams::counters", "the S-buffer needs at least one shared counter");
  setK(p.k, 2u);
  storageSpec_.set(abi::kSpecCounters, p.counters).set(abi::kSpecBoundByK, 1u);
}

void KPlusSBufferMethod::prepare(const SceneGpu& scene) { capacity_ = countExact(scene, keep_); }

void KPlusSBufferMethod::capture(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) {
  if (capacity_ == 0) prepare(scene);
  setCapacity(capacity_, name_, "exact storage of one frame's fragments");
  const uint32_t pixels = scene.width() * scene.height();
  pixelWords = g.createBuffer("kplus_sb.counts", {uint64_t(pixels) * 4});
  linkWords = g.createBuffer("kplus_sb.addresses", {uint64_t(pixels) * 4});
  sharedCounters = g.createBuffer("kplus_sb.shared_counters", {uint64_t(2 * params_.counters + 1) * 4});
  lockWords = g.createBuffer("kplus_sb.semaphores", {uint64_t(pixels) * 4});
  fillWords = g.createBuffer("kplus_sb.fill", {uint64_t(pixels) * 4});
  createNodes(g, "kplus_sb.nodes", capacity_);
  createStats(g);
  addClearPass(g, "kplus_sb.clear",
               {{pixelWords, 0u}, {sharedCounters, 0u}, {lockWords, 0u}, {fillWords, 0u}, {statsBuffer, 0u}});
  addGeometryPass(g, scene, h, "kplus_sb.count", gpu::shader("count.frag"),
                  {{pixelWords, Access::StorageReadWriteFragment}});
  // Offsets from the bounded counts min(f(p), k) (spec constant 8), eq. 5.1.
  // sbuffer_offsets.comp writes the counts in its tile-hash branch: synchronization
  // validation judges the shader's static accesses, not the branch a spec constant takes,
  // so the counts are declared read-write (the graph then orders the later reads after it).
  addComputePass(g, "kplus_sb.offsets", gpu::shader("sbuffer_offsets.comp"),
                 {{pixelWords, Access::StorageReadWriteCompute},
                  {linkWords, Access::StorageWriteCompute},
                  {sharedCounters, Access::StorageReadWriteCompute}},
                 (pixels + 255) / 256, {pixels, scene.width(), scene.height()});
  addComputePass(g, "kplus_sb.counters", gpu::shader("sbuffer_counters.comp"),
                 {{sharedCounters, Access::StorageReadWriteCompute}, {statsBuffer, Access::StorageReadWriteCompute}}, 1,
                 {});
  addGeometryPass(g, scene, h, "kplus_sb.store", gpu::shader("kplus_sb_store.frag"),
                  {{pixelWords, Access::StorageReadFragment},
                   {linkWords, Access::StorageReadFragment},
                   {sharedCounters, Access::StorageReadFragment},
                   {lockWords, Access::StorageReadWriteFragment},
                   {fillWords, Access::StorageReadWriteFragment},
                   {nodes, Access::StorageReadWriteFragment},
                   {statsBuffer, Access::StorageReadWriteFragment}});
}

uint64_t KPlusSBufferMethod::bytesNeeded(uint64_t, uint32_t w, uint32_t h) const {
  return uint64_t(w) * h * 16 + capacity_ * 16 + (2ull * params_.counters + 1) * 4;
}

}  // namespace strata::passes
