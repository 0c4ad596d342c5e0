#version 460
// Geometry pass `trim_closest` of the trim variants (passes/peel/peel_table.cpp lists which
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
  // Alg. 8.10 ClosestRender, pass 2 of trim_2pass: the closest fragment after p.depth. The
  // Z-test of the thesis keeps an arbitrary one of coplanar closest fragments; here the
  // depth comes from pass 1 and the smallest primitive id at it is kept.
  if (TSTATE(p, T_DONE) == 0u && z == TSTATE(p, T_F)) atomicMin(TSTATE(p, T_FKEY), keyOf(id, front));
}
