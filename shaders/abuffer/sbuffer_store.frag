#version 460
// S-buffer store pass (thesis 5.1.3). linkWords[p] holds p.address of eq. 5.1 and advances
// by one per stored fragment; the node index is the offset of eq. 5.2:
//   A(p) = p.address + Cpr(H(p)),  offset = A(p) for H(p) in G1, total - 1 - A(p) in G2,
// with H(p) = (p.x + width * p.y) mod S and G1 = {0 .. floor(S/2)}.
#extension GL_GOOGLE_include_directive : require
#include "capture_frag.glsl"
#include "capture_storage.glsl"

void main() {
  uint p = pixelIndex();
  uint h = p % kCounters;
  uint a = atomicAdd(linkWords[p], 1u) + sharedCounters[kCounters + h];
  uint total = sharedCounters[2u * kCounters];
  uint node = h <= kCounters / 2u ? a : total - 1u - a;
  if (node < kCapacity) storeNode(node, makeFragment());
  else atomicAdd(stats.geometryOverflow, 1u);
}
