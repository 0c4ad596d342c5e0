#version 460
// Initial geometry pass of trimdyn_dual (passes/peel/peel_table.cpp; thesis 8.1.2, 2.4.2):
// as trimdyn_init.frag, and the farthest layer (atomicMax), where the back end starts.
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
  uint w = fragmentFrontFacing(f) ? 1u : 0xffffffffu;
  atomicMin(TSTATE(p, T_F), f.x);
  atomicMax(TSTATE(p, T_B), f.x);
  if (c != 1u) atomicAdd(DSTATE(p, s, D_TOTR), w);
  if (c != 0u) atomicAdd(DSTATE(p, s, D_TOTC), w);
}
