#version 460
// S-buffer memory referencing, eq. 5.1: every non-empty pixel adds its count to the shared
// counter H(p) = p mod S and keeps the old value as p.address.
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 256) in;
#include "capture_storage.glsl"
layout(push_constant) uniform Params { uint n; } params;
layout(constant_id = kSpecBoundByK) const uint kBoundByK = 0u;

void main() {
  uint p = gl_GlobalInvocationID.x;
  if (p >= params.n) return;
  // kplus_sb sizes each pixel's region by the bounded count min(f(p), k) (7.1.3).
  uint c = kBoundByK != 0u ? min(pixelWords[p], kK) : pixelWords[p];
  linkWords[p] = c > 0u ? atomicAdd(sharedCounters[p % kCounters], c) : 0u;
}
