// The one-pass k-buffers (thesis 1.3.3, 7.1): k slots per pixel, filled in one geometry pass.
//   kplus_array, kplus_heap: the k+-buffer with a per-pixel spin lock on atomics (Alg. 7.6),
//     max-array (7.1.2) or max-heap (Alg. 7.7) insertion, culling before the lock;
//   kplus_array_il, kplus_heap_il: the same insertion under fragment shader pixel interlock
//     (no lock), where the device offers it (not lavapipe);
//   kbuffer: the classic k-buffer, the same insertion with no synchronization at all (its
//     read-modify-write hazards are the point of the comparison).
// Storage: W*H*(4 + 4 + 16k) bytes (fill counter, semaphore, k fragments).
#pragma once

#include "common/fragment_capture.h"

namespace strata::passes {

class KPlusMethod final : public FragmentCapture {
 public:
  enum class Sync { SpinLock, Interlock, None };
  KPlusMethod(gpu::Context& ctx, const MethodParams& p, bool heap, Sync sync);
  void capture(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) override;
  uint64_t bytesNeeded(uint64_t fragments, uint32_t w, uint32_t h) const override;

 private:
  Sync sync_;
};

/// KB-MDT (1.3.3): two passes; pass 1 keeps the k smallest 32-bit keys (24-bit depth, 8 bits
/// of primitive id) per pixel by cascaded atomicMin, pass 2 stores the payload of the
/// fragments whose key survived. Close depths collapse: inexact by design.
class KbMdtMethod final : public FragmentCapture {
 public:
  KbMdtMethod(gpu::Context& ctx, const MethodParams& p);
  void capture(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) override;
  uint64_t bytesNeeded(uint64_t fragments, uint32_t w, uint32_t h) const override;
};

/// kb_mdt64: one pass, depth:colour keys in 64-bit atomicMin cascades (needs
/// shaderBufferInt64Atomics). No primitive id fits: ties in depth are ordered by colour.
class KbMdt64Method final : public FragmentCapture {
 public:
  KbMdt64Method(gpu::Context& ctx, const MethodParams& p);
  void capture(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) override;
  uint64_t bytesNeeded(uint64_t fragments, uint32_t w, uint32_t h) const override;
};

/// K+B-SB (7.1.3): count pass, S-buffer offsets for exactly sum(min(f(p), k)) slots, and a
/// locked store into each pixel's region, array or heap per pixel (heap if f(p) > k > 16).
class KPlusSBufferMethod final : public FragmentCapture {
 public:
  KPlusSBufferMethod(gpu::Context& ctx, const MethodParams& p);
  void prepare(const SceneGpu& scene) override;
  void capture(graph::Graph& g, const SceneGpu& scene, const SceneGpu::Handles& h) override;
  uint64_t bytesNeeded(uint64_t fragments, uint32_t w, uint32_t h) const override;

 private:
  uint64_t capacity_ = 0;
};

}  // namespace strata::passes
