#version 460
// k+-buffer store pass (thesis 7.1.1-7.1.2, Alg. 7.6): the k nearest fragments per pixel in
// one geometry pass. A fragment at or behind the pixel's current maximum (slot 0) is culled
// before taking the lock. The per-pixel semaphore is taken with an atomic exchange in the
// acquire-and-release-in-one-branch form (the other form deadlocks on GPUs without forward
// progress guarantees, and exits at lavapipe's loop cap with a wrong result: LAVAPIPE.md);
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
  // Cull before the lock: once full, slot 0 only ever decreases, so a stale read can only
  // fail to cull, never cull wrongly.
  if (pixelWords[p] >= kK && !fragmentLess(f, loadNode(base))) return;
#if defined(INTERLOCK)
#elif defined(NOLOCK)
  pixelWords[p] = kInsert(heap, base, kK, pixelWords[p], f);
#else
  bool done = false;
  for (uint spin = 0u; spin < kSpinLimit; ++spin) {
    if (atomicExchange(lockWords[p], 1u) == 0u) {
      pixelWords[p] = kInsert(heap, base, kK, pixelWords[p], f);
      memoryBarrierBuffer();
      atomicExchange(lockWords[p], 0u);
      done = true;
      break;
    }
  }
  if (!done) atomicAdd(stats.geometryOverflow, 1u);
#endif
}
