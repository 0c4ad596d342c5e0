#version 460
// Geometry pass `peel_bun_ll` of the peeling family (passes/peel/peel_table.cpp lists which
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
  // BUN-LL (6.2.4): the fragment joins its bucket's list; the pool is split evenly between
  // the buckets (the non-adaptive scheme), each with its own address counter.
  uint b = bucketOf(p, z);
  uint region = kCapacity / kBuckets;
  uint i = atomicAdd(sharedCounters[b], 1u);
  if (i < region) {
    uint node = b * region + i;
    storeNode(node, f);
    linkWords[node] = atomicExchange(pixelWords[p * kBuckets + b], node);
  } else {
    atomicAdd(stats.geometryOverflow, 1u);
  }
}
