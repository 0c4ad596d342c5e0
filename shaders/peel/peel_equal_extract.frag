#version 460
// Geometry pass `peel_equal_extract` of the peeling family (passes/peel/peel_table.cpp lists which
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
  // F2B-3P shading pass: the fragments of the two identifiers found.
  if (id == STATE(p, W_NFLO)) storeSlot(p, 0u, f);
  if (id == STATE(p, W_NFHI)) storeSlot(p, 1u, f);
}
