#version 460
// K+B-SB store pass (thesis 7.1.3): the pixel's region holds c = min(f(p), k) fragments at
// the S-buffer offset of eq. 5.2 computed from the bounded counts. Array or heap is chosen
// per pixel: heap when f(p) > k and k > 16. Same lock as kplus_store.glsl.
#extension GL_GOOGLE_include_directive : require
#include "capture_frag.glsl"
#include "kbuffer_insert.glsl"

void main() {
  uint p = pixelIndex();
  Fragment f = makeFragment();
  uint count = pixelWords[p];
  uint cap = min(count, kK);
  uint h = p % kCounters;
  uint a = linkWords[p] + sharedCounters[kCounters + h];  // A(p) for the pixel's first slot
  uint total = sharedCounters[2u * kCounters];
  uint base = h <= kCounters / 2u ? a : total - a - cap;
  if (base + cap > kCapacity) {
    atomicAdd(stats.geometryOverflow, 1u);
    return;
  }
  bool heap = count > kK && kK > 16u;
  if (fillWords[p] >= cap && !fragmentLess(f, loadNode(base))) return;
  bool done = false;
  for (uint spin = 0u; spin < kSpinLimit; ++spin) {
    if (atomicExchange(lockWords[p], 1u) == 0u) {
      fillWords[p] = kInsert(heap, base, cap, fillWords[p], f);
      memoryBarrierBuffer();
      atomicExchange(lockWords[p], 0u);
      done = true;
      break;
    }
  }
  if (!done) atomicAdd(stats.geometryOverflow, 1u);
}
