#version 460
// k+-buffer store pass (thesis 7.1.1-7.1.2, Alg. 7.6): the k nearest fragments per pixel in
// one geometry pass. A fragment that finds the pixel full and lies behind its current
// maximum (slot 0) in depth is culled before taking the lock. The fill phase (max-array and
// max-heap) takes no lock: until a pixel's k slots are taken a fragment takes one with an
// atomic counter (every fragment is kept then). The per-pixel semaphore is taken in the acquire-and-release-in-one-branch form (the other form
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
  // Spin lock (Alg. 7.6) with a lock-free fill phase (issue 17), max-array and max-heap alike:
  // while a pixel holds fewer than k fragments every fragment is kept, so a fragment takes the
  // next slot with one atomic, as ab_fixed does (pixelWords counts every fragment of the
  // pixel that is not depth-tested away; the resolve reads min(count, k)), and reports its slot written
  // (lockWords += kWrittenOne, after a barrier that orders its node store first). The
  // fragments that find the k slots taken go through the lock; the first of them to hold it
  // with all k writes reported brings the region into max-array / max-heap order and sets
  // kReady as it releases, so the full-phase insertion (Alg. 7.7) and the cull find the
  // maximum at slot 0. At k >= the deepest pixel no fragment takes the lock.
  // lockWords: bit 0 the lock, bits 1..30 the slots written, bit 31 ready.
  const uint kLocked = 1u, kWrittenOne = 2u, kReady = 0x80000000u;
  // The slot first: while the pixel is filling (and at k >= its depth, always) a fragment
  // costs one atomic, its store and one atomic to report it, and nothing of the full phase
  // is taken (llvmpipe runs that code masked, at no memory access: issue 17). A fragment
  // that finds the k slots taken has counted itself too: the count keeps growing, the
  // resolve reads min(count, k).
  uint slot = atomicAdd(pixelWords[p], 1u);
  if (slot < kK) {
    storeNode(base + slot, f);
    memoryBarrierBuffer();
    atomicAdd(lockWords[p], kWrittenOne);
  }
  // Converged here: a fragment spinning below never waits on a lane that has yet to write.
  if (slot < kK) return;
  // Cull before the lock, on the depth word only: once ready, slot 0's fragment only ever
  // decreases, so any value read there is at or behind the current maximum, and a fragment
  // strictly behind it in depth is not among the k nearest. One 32-bit word cannot be read
  // torn while a lock holder rewrites slot 0 (a depth and primitive id read as two words
  // could pair an old depth with a new id and cull wrongly); equal depths go through the
  // lock. The barrier orders the slot read after the ready read (the ordering fragment
  // wrote the region, then a barrier, then kReady).
  bool ready = (lockWords[p] & kReady) != 0u;
  if (ready) {
    memoryBarrierBuffer();
    if (f.x > loadNodeDepth(base)) return;
  }
  bool done = false;
  for (uint spin = 0u; spin < kSpinLimit; ++spin) {
    // One atomic takes the lock and reads ready and the slots written.
    uint w = atomicOr(lockWords[p], kLocked);
    if ((w & kLocked) == 0u) {
      memoryBarrierBuffer();  // acquire: the region's reads after the lock (and the k writes)
      bool ordered = (w & kReady) != 0u;
      // Not ready and some fill write not yet reported: release and spin again (bounded).
      done = ordered || (w >> 1) >= kK;
      if (done) kFullInsert(heap, base, kK, ordered, f);
      memoryBarrierBuffer();  // release: the region's writes before the lock is seen free
      // Release; the fragment that ordered the region also sets kReady (bit 31 is 0 then,
      // the count bits below it are never carried into).
      atomicXor(lockWords[p], done && !ordered ? kLocked | kReady : kLocked);
      if (done) break;
    }
  }
  if (!done) atomicAdd(stats.geometryOverflow, 1u);
#endif
}
