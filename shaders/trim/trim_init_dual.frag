#version 460
// Geometry pass `trim_init_dual` of the trim variants (passes/peel/peel_table.cpp lists which
// variants draw it; thesis 8.1.2). No hardware depth test: the layers are found and counted
// with 32-bit storage atomics (the thesis's MAX / ADD blending), coplanar ones included.
#extension GL_GOOGLE_include_directive : require
// Peeling picks its own fragment tests (a discard before a depth write must stay late).
#define STRATA_LATE_FRAGMENT_TESTS
#include "capture_frag.glsl"
#include "trim_peel_state.glsl"

void main() {
  uint p = pixelIndex();
  Fragment f = makeFragment();
  uint z = f.x, id = f.z;
  bool front = fragmentFrontFacing(f);
  // Initial pass of the peeling variants: the nearest layer (DUAL: and the farthest), and the
  // pixel's whole signed count (Alg. 8.9 with p.depth = infinity): w behind the last layer,
  // which starts DUAL's back end and flags open surfaces (w != 0 at the far end).
  atomicMin(TSTATE(p, T_F), z);
  atomicMax(TSTATE(p, T_B), z);
  atomicAdd(TSTATE(p, front ? T_TF : T_TB), 1u);
}
