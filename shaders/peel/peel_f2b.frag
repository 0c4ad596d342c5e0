#version 460
// Geometry pass `peel_f2b` of the peeling family (passes/peel/peel_table.cpp lists which
// variants draw it; shaders/include/peel_state.glsl documents the state words).
#extension GL_GOOGLE_include_directive : require
// Peeling picks its own fragment tests (a discard before a depth write must stay late).
#define STRATA_LATE_FRAGMENT_TESTS
#include "capture_frag.glsl"
#include "peel_state.glsl"

layout(location = 0) out uvec4 outFragment;

void main() {
  uint p = pixelIndex();
  // F2B (2.4.2) and the depth pass of Alg. 6.4: the depth test (LESS) keeps the nearest
  // fragment behind the last layer; the fragments at or in front of it are dropped first,
  // before any shading (the discard disables early-z: every fragment runs this test).
  if (STATE(p, W_STARTED) != 0u && floatBitsToUint(gl_FragCoord.z) <= STATE(p, W_LAST)) discard;
  Fragment f = makeFragment();
  uint z = f.x, id = f.z;
  outFragment = f;
}
