#version 460
// Geometry pass `peel_bun_keys` of the peeling family (passes/peel/peel_table.cpp lists which
// variants draw it; shaders/include/peel_state.glsl documents the state words).
#extension GL_GOOGLE_include_directive : require
// Peeling picks its own fragment tests (a discard before a depth write must stay late).
#define STRATA_LATE_FRAGMENT_TESTS
#include "capture_frag.glsl"
#include "peel_state.glsl"
#include "peel_bucket.glsl"

void main() {
  uint p = pixelIndex();
  Fragment f = makeFragment();
  uint z = f.x, id = f.z;
  // BUN (2.4.2): per bucket, the min and max depth (and how many fragments fell in it).
  uint b = bucketOf(p, z);
  atomicMin(lockWords[bucketWord(p, b, 0u)], z);
  atomicMax(lockWords[bucketWord(p, b, 1u)], z);
  atomicAdd(lockWords[bucketWord(p, b, 2u)], 1u);
}
