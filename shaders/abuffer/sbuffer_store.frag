#version 460
// S-buffer store pass (thesis 5.1.3). The node index is the offset of eq. 5.2:
//   A(p) = p.address + Cpr(H(p)),  offset = A(p) for H(p) in G1, total - 1 - A(p) in G2.
// Eq. 5.1 hash: linkWords[p] holds p.address and advances by one per stored fragment.
// Tile hash (sbuffer_hash.glsl): p.address = the tile's address linkWords[t] + the pixel's
// local offset pixelWords[p], which advances.
#extension GL_GOOGLE_include_directive : require
#include "capture_frag.glsl"
#include "capture_storage.glsl"
#include "sbuffer_hash.glsl"

void main() {
  uvec2 xy = uvec2(gl_FragCoord.xy);
  uint width = uint(frame.viewport.x);
  uint h = counterOf(xy, width);
  uint address = kCounterHash == 0u ? atomicAdd(linkWords[pixelIndex()], 1u)
                                    : linkWords[tileOf(xy, width)] + atomicAdd(pixelWords[pixelIndex()], 1u);
  uint node = sbufferNode(h, address + sharedCounters[kCounters + h]);
  if (node < kCapacity) storeNode(node, makeFragment());
  else atomicAdd(stats.geometryOverflow, 1u);
}
