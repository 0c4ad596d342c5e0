#version 460
// k+-buffer store pass (thesis 7.1.1-7.1.2, Alg. 7.6): the k nearest fragments per pixel in
// one geometry pass. A fragment at or behind the pixel's current maximum (slot 0) is culled
// before taking the lock. The max-heap's fill phase takes no lock: until a pixel's k slots are
// taken a fragment takes one with an atomic counter (every fragment is kept then). The
// per-pixel semaphore is taken in the acquire-and-release-in-one-branch form (the other form
// deadlocks on GPUs without forward progress guarantees, and exits at lavapipe's loop cap with
// a wrong result: LAVAPIPE.md);
// spinning is bounded, and a fragment that gives up is counted, never lost silently.
// Compiled three ways: KPLUS (lock), INTERLOCK (fragment shader pixel interlock, no lock),
// NOLOCK (the classic k-buffer's unsynchronized read-modify-write, 1.3.3).
#extension GL_GOOGLE_include_directive : require
#if defined(INTERLOCK)
#extension GL_ARB_fragment_shader_interlock : require
layout(pixel_interlock_ordered) in;
#endif
#include "capture_frag.glsl"
#include "kbuffer_insert.glsl"

void main() {
  uint p = pixelIndex();
  Fragment f = makeFragment();
  uint base = p * kK;
  bool heap = kUseHeap == 1u;
#if defined(INTERLOCK)
  // Interlock: begin/end must be in main's uniform control flow, so cull inside.
  beginInvocationInterlockARB();
  if (pixelWords[p] < kK || fragmentLess(f, loadNode(base))) pixelWords[p] = kInsert(heap, base, kK, pixelWords[p], f);
  endInvocationInterlockARB();
  return;
#endif
#if defined(NOLOCK)
  // Cull first: once full, slot 0 only ever decreases, so a stale read can only fail to
  // cull, never cull wrongly.
  if (pixelWords[p] >= kK && !fragmentLess(f, loadNode(base))) return;
  pixelWords[p] = kInsert(heap, base, kK, pixelWords[p], f);
#else
  if (!heap) {
    // Max-array: the lock for every fragment (Alg. 7.6). The lock-free fill phase below
    // measured 13 % more instructions for the array on lavapipe (llvmpipe runs the masked
    // full-phase code for every batch, and the array's not-full insertion is short), so the
    // array keeps this form; kUseHeap is a spec constant, so only one of the two is compiled.
    // Cull before the lock: once full, slot 0 only ever decreases, so a stale read can only
    // fail to cull, never cull wrongly.
    if (pixelWords[p] >= kK && !fragmentLess(f, loadNode(base))) return;
    bool stored = false;
    for (uint spin = 0u; spin < kSpinLimit; ++spin) {
      if (atomicExchange(lockWords[p], 1u) == 0u) {
        pixelWords[p] = kInsert(false, base, kK, pixelWords[p], f);
        memoryBarrierBuffer();
        atomicExchange(lockWords[p], 0u);
        stored = true;
        break;
      }
    }
    if (!stored) atomicAdd(stats.geometryOverflow, 1u);
    return;
  }
  // Max-heap: fill phase without the lock (issue 17): while a pixel holds fewer than k fragments every
  // fragment is kept, so a fragment takes the next slot with one atomic, as ab_fixed does
  // (pixelWords counts the fragments that took or asked for a slot; the resolve reads
  // min(count, k)), and reports its slot written (lockWords += kWrittenOne). The fragments
  // that find the k slots taken go through the lock (Alg. 7.6); the first of them waits for
  // the k writes, brings the region into max-array / max-heap order and sets kReady, so the
  // full-phase insertion (Alg. 7.7) and the cull find the maximum at slot 0 as before. At
  // k >= the deepest pixel no fragment takes the lock. lockWords: bit 0 the lock, bits
  // 1..30 the slots written, bit 31 ready.
  const uint kLocked = 1u, kWrittenOne = 2u, kReady = 0x80000000u;
  // Cull before the lock: once ready, slot 0 only ever decreases, so a stale read can only
  // fail to cull, never cull wrongly.
  bool ready = (lockWords[p] & kReady) != 0u;
  if (ready && !fragmentLess(f, loadNode(base))) return;
  uint slot = ready ? kK : atomicAdd(pixelWords[p], 1u);
  if (slot < kK) {
    storeNode(base + slot, f);
    memoryBarrierBuffer();
    atomicAdd(lockWords[p], kWrittenOne);
  }
  // Converged here: a fragment spinning below never waits on a lane that has yet to write.
  if (slot < kK) return;
  bool done = false;
  for (uint spin = 0u; spin < kSpinLimit; ++spin) {
    if ((atomicOr(lockWords[p], kLocked) & kLocked) == 0u) {
      bool inserted = true;
      if ((atomicOr(lockWords[p], 0u) & kReady) == 0u) {
        // Every slot taken; wait (bounded) for their writes.
        uint written = 0u;
        for (uint w = 0u; w < kSpinLimit && written < kK; ++w) written = (atomicOr(lockWords[p], 0u) & ~kReady) >> 1;
        inserted = written >= kK;
        if (inserted) {
          readyFullRegion(heap, base, kK);
          memoryBarrierBuffer();
          atomicOr(lockWords[p], kReady);
        }
      }
      if (inserted) kInsert(heap, base, kK, kK, f);
      memoryBarrierBuffer();
      atomicAnd(lockWords[p], ~kLocked);
      done = inserted;
      break;
    }
  }
  if (!done) atomicAdd(stats.geometryOverflow, 1u);
#endif
}
