#version 460
// Geometry pass `peel_bun_payload` of the peeling family (passes/peel/peel_table.cpp lists which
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
  // BUN: the fragments at a bucket's min / max depth store their payload (one per end; the
  // rest of the bucket is lost and counted by the gather step).
  uint b = bucketOf(p, z);
  uint lo = lockWords[bucketWord(p, b, 0u)], hi = lockWords[bucketWord(p, b, 1u)];
  uint slot = z == lo ? 2u * b : (z == hi ? 2u * b + 1u : kNone);
  if (slot != kNone && claimNode(p * 2u * kBuckets + slot, id)) storeNode(p * 2u * kBuckets + slot, f);
}
