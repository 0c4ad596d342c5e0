#version 460
// Geometry pass `peel_equal_kb` of the peeling family (passes/peel/peel_table.cpp lists which
// variants draw it; shaders/include/peel_state.glsl documents the state words).
#extension GL_GOOGLE_include_directive : require
// Peeling picks its own fragment tests (a discard before a depth write must stay late).
#define STRATA_LATE_FRAGMENT_TESTS
#include "capture_frag.glsl"
#include "peel_state.glsl"

// EQUAL-test passes write storage: the depth test must run before the shader (early-z), or
// fragments that fail it would still have their side effects.
layout(early_fragment_tests) in;

void main() {
  uint p = pixelIndex();
  Fragment f = makeFragment();
  uint z = f.x, id = f.z;
  // Alg. 6.5, F2B-KB: the first empty array entry takes the fragment (the KB loop, made
  // race-free by claiming the entry with a compare-and-swap on its primitive-id word).
  bool stored = false;
  for (uint i = 0u; i < kArrayLength && !stored; ++i) {
    if (atomicCompSwap(fillWords[slotPrimitiveWord(p, i)], 0u, id) == 0u) {
      uint b = (p * kSlotFragments + i) * 4u;
      fillWords[b] = f.x;
      fillWords[b + 1u] = f.y;
      fillWords[b + 3u] = f.w;
      stored = true;
    }
  }
  if (!stored) atomicAdd(stats.geometryOverflow, 1u);
  atomicAdd(STATE(p, W_CNTF), 1u);
  STATE(p, W_NEXTF) = z;
}
