// BUN / BUN-LL (thesis 2.4.2, 6.2.4): the depth bucket of a fragment.
#ifndef STRATA_PEEL_BUCKET_GLSL
#define STRATA_PEEL_BUCKET_GLSL
#include "peel_state.glsl"

// The bucket of depth z in [lo, hi] (BUN, BUN-LL): uniform subintervals; both passes of BUN
// compute it from the same words, so a fragment always lands in the same bucket.
uint bucketOf(uint p, uint z) {
  float lo = uintBitsToFloat(STATE(p, W_F)), hi = uintBitsToFloat(STATE(p, W_B));
  if (hi <= lo) return 0u;
  float t = (uintBitsToFloat(z) - lo) / (hi - lo);
  return min(uint(t * float(kBuckets)), kBuckets - 1u);
}

#endif
