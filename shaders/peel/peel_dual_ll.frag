#version 460
// Geometry pass `peel_dual_ll` of the peeling family (passes/peel/peel_table.cpp lists which
// variants draw it; shaders/include/peel_state.glsl documents the state words).
#extension GL_GOOGLE_include_directive : require
// Peeling picks its own fragment tests (a discard before a depth write must stay late).
#define STRATA_LATE_FRAGMENT_TESTS
#include "capture_frag.glsl"
#include "peel_state.glsl"

void main() {
  uint p = pixelIndex();
  Fragment f = makeFragment();
  uint z = f.x, id = f.z;
  // DUAL (2.4.2), one pass per iteration: the fragments at the current min and max depth
  // are peeled, the ones strictly between give the next min-max pair.
  uint F = STATE(p, W_F), B = STATE(p, W_B);
  bool back = B > F && z == B;
  if (z == F || back) {
    // DUAL-LL (6.2.3): every fragment at either end into the list; back layers from the end.
    appendLayer(p, f, back);
  } else if (z > F && z < B) {
    atomicMin(STATE(p, W_NEXTF), z);
    atomicMax(STATE(p, W_NEXTB), z);
  }
}
