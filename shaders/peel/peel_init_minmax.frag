#version 460
// Geometry pass `peel_init_minmax` of the peeling family (passes/peel/peel_table.cpp lists which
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
  // DUAL's initial min-max depth; BUN's bounding pass (the depth range of the pixel).
  atomicMin(STATE(p, W_F), z);
  atomicMax(STATE(p, W_B), z);
}
