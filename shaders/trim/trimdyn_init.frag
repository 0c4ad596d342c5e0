#version 460
// Initial geometry pass of the dynamic-rule trim variants (passes/peel/peel_table.cpp:
// trimdyn_f2b; thesis 8.1.2). No hardware depth test: storage atomics (the thesis's MAX /
// ADD blending). The nearest layer of the merged S_t + S_r list, and per surface the whole
// signed count of its S_t and of its S_r fragments (open surfaces: w != 0 at the far end).
// The reference copy of an unmoved triangle is not drawn in effect (frame.class: its S_t
// copy stands for both), so it is skipped here as in the resolve.
#extension GL_GOOGLE_include_directive : require
#define STRATA_LATE_FRAGMENT_TESTS
#include "capture_frag.glsl"
#include "trimdyn_peel_state.glsl"

void main() {
  uint p = pixelIndex();
  Fragment f = makeFragment();
  uint s;
  uint c = dynFrameClass(f, s);
  if (c == kDynSkip) return;
  uint w = fragmentFrontFacing(f) ? 1u : 0xffffffffu;  // +-1 (two's complement sums)
  atomicMin(TSTATE(p, T_F), f.x);
  if (c != 1u) atomicAdd(DSTATE(p, s, D_TOTR), w);
  if (c != 0u) atomicAdd(DSTATE(p, s, D_TOTC), w);
}
