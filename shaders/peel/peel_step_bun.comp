#version 460
// Per-pixel step `peel_step_bun` of the peeling family (passes/peel/peel_table.cpp lists
// which variants run it; shaders/include/peel_step_common.glsl has what every step shares).
#extension GL_GOOGLE_include_directive : require
#include "peel_step_common.glsl"

void main() {
  uint p = gl_GlobalInvocationID.x;
  if (p >= params.width * params.height) return;
  bool worked = false, more = false;
  // BUN gather: each bucket's min and max fragment are kept; the rest of a bucket is lost,
  // and counted.
  for (uint b = 0u; b < kBuckets; ++b) {
    uint n = lockWords[bucketWord(p, b, 2u)];
    if (n == 0u) continue;
    // The kept fragments stay where they are (the resolve reads the slots); composite
    // mode composites them here.
    uint kept = 0u;
    for (uint e = 0u; e < 2u; ++e) {
      Fragment f = loadNode(p * 2u * kBuckets + 2u * b + e);
      if (f.z == 0u) continue;
      ++kept;
      if (kComposite != 0u) keepFragment(p, f, false);
    }
    if (n > kept) atomicAdd(stats.geometryOverflow, n - kept);
  }
  finishStep(p, worked, more);
}
