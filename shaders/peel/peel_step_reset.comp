#version 460
// Per-pixel step `peel_step_reset` of the peeling family (passes/peel/peel_table.cpp lists
// which variants run it; shaders/include/peel_step_common.glsl has what every step shares).
#extension GL_GOOGLE_include_directive : require
#include "peel_step_common.glsl"

void main() {
  uint p = gl_GlobalInvocationID.x;
  if (p >= params.width * params.height) return;
  // Start of a frame: nothing peeled, every window open, every min/max empty.
  for (uint w = 0u; w < kStateWords; ++w) STATE(p, w) = 0u;
  if (kBunLayout != 0u) {
    STATE(p, W_F) = kNone;
    for (uint b = 0u; b < kBuckets; ++b) lockWords[bucketWord(p, b, 0u)] = kNone;
  } else {
    STATE(p, W_F) = kNone;
    STATE(p, W_FHI) = kNone;
    STATE(p, W_BHI) = kNone;
    STATE(p, W_NEXTF) = kNone;
    STATE(p, W_NFLO) = kNone;
    STATE(p, W_NBLO) = kNone;
  }
  if (kComposite != 0u) {
    lockWords[accumWord(p, 3u)] = floatBitsToUint(1.0);  // nothing in front: fully transmissive
    lockWords[accumWord(p, 7u)] = floatBitsToUint(1.0);
  }
}
