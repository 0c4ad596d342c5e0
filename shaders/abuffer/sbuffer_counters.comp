#version 460
// S-buffer: prefix sums of the S shared counters (thesis 5.1.2). Forward for G1 =
// {0 .. floor(S/2)}, inverse (accumulated from the end) for G2, so each half is summed
// alone (the inverse mapping of eq. 5.2). Writes Cpr to [S, 2S) and the total to [2S].
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 1) in;
#include "capture_storage.glsl"

void main() {
  uint g1Last = kCounters / 2u;
  uint sum = 0u;
  for (uint i = 0u; i <= g1Last && i < kCounters; ++i) {
    sharedCounters[kCounters + i] = sum;
    sum += sharedCounters[i];
  }
  uint back = 0u;
  for (uint j = 0u; j + g1Last + 1u < kCounters; ++j) {
    uint i = kCounters - 1u - j;  // from the end towards G1
    sharedCounters[kCounters + i] = back;
    back += sharedCounters[i];
  }
  sharedCounters[2u * kCounters] = sum + back;
  stats.totalStored = sum + back;
}
